#pragma once
// A 5 x 7 pixel font (with 2 rows below the baseline for g, j, p, q, y) (digits, lower-case
// letters, a little punctuation) for the labels of `skelgraph render`. Characters it lacks are
// drawn as blanks.

#include "render_image.hpp"

#include <string_view>

namespace skelgraph::render {

/// Width in pixels of `text` drawn at integer magnification `scale` (6 x scale per character,
/// less the last column of spacing).
int textWidth(std::string_view text, int scale);
/// Height in pixels of a line of text above the baseline (7 x scale); descenders reach 2 x
/// scale below it.
int textHeight(int scale);
/// Draws `text` with its top-left corner at (x, y); pixels outside the image are skipped.
void drawText(Image& image, int x, int y, std::string_view text, int scale, Rgb colour);

}  // namespace skelgraph::render
