#pragma once
// Reading the rows of an ascii point-cloud body ourselves, before PCL does: PCL's ascii
// readers turn words into zeros and skip short or long rows without a word, so a damaged
// file would load as a wrong map. We hold every row against the header instead.

#include <cstddef>
#include <functional>
#include <istream>
#include <string_view>
#include <vector>

namespace skelgraph::io_detail {

/// Lines from the stream's position to its end that hold more than white space (a last line
/// without a newline counts too).
std::size_t countNonBlankLines(std::istream& in);

/// Calls check(line_number, tokens) for each of the first `rows` non-blank lines from the
/// stream's position (line numbers count from `first_line`); returns how many it saw (fewer
/// than `rows` when the body ends early). `check` throws to reject a row.
std::size_t forEachAsciiRow(
    std::istream& in, std::size_t rows, std::size_t first_line,
    const std::function<void(std::size_t, const std::vector<std::string_view>&)>& check);

/// A decimal number as PCD and PLY write them (also nan and inf, which PCD allows).
bool isNumber(std::string_view token);

/// Throws std::runtime_error("corrupt data: line N: ...") unless every token is a number.
void requireNumbers(std::size_t line, const std::vector<std::string_view>& tokens);

}  // namespace skelgraph::io_detail
