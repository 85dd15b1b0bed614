#pragma once
// Counting the rows of an ascii point-cloud body, to hold them against the header's promise.

#include <cstddef>
#include <istream>

namespace skelgraph::io_detail {

/// Lines from the stream's position to its end that hold more than white space (a last line
/// without a newline counts too).
std::size_t countNonBlankLines(std::istream& in);

}  // namespace skelgraph::io_detail
