#include "io/text_lines.hpp"

#include <array>
#include <charconv>
#include <stdexcept>
#include <string>

namespace skelgraph::io_detail {

std::size_t countNonBlankLines(std::istream& in) {
  std::size_t lines = 0;
  bool blank = true;
  std::array<char, 1 << 16> buf{};
  while (in) {
    in.read(buf.data(), std::streamsize(buf.size()));
    const auto got = std::size_t(in.gcount());
    for (std::size_t i = 0; i < got; ++i) {
      const char c = buf[i];
      if (c == '\n') {
        if (!blank) ++lines;
        blank = true;
      } else if (c != ' ' && c != '\t' && c != '\r') {
        blank = false;
      }
    }
  }
  return blank ? lines : lines + 1;
}

std::size_t forEachAsciiRow(
    std::istream& in, std::size_t rows, std::size_t first_line,
    const std::function<void(std::size_t, const std::vector<std::string_view>&)>& check) {
  std::size_t seen = 0;
  std::string line;
  std::vector<std::string_view> tokens;
  for (std::size_t number = first_line; seen < rows && std::getline(in, line); ++number) {
    tokens.clear();
    const std::string_view text(line);
    std::size_t pos = 0;
    while (pos < text.size()) {
      const std::size_t begin = text.find_first_not_of(" \t\r", pos);
      if (begin == std::string_view::npos) break;
      const std::size_t end = std::min(text.find_first_of(" \t\r", begin), text.size());
      tokens.push_back(text.substr(begin, end - begin));
      pos = end;
    }
    if (tokens.empty()) continue;
    check(number, tokens);
    ++seen;
  }
  return seen;
}

bool isNumber(std::string_view token) {
  if (token.size() > 1 && token.front() == '+') token.remove_prefix(1);
  double value = 0;
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  // Out of range (1e999) is still a number: the coordinate check refuses it later.
  return (error == std::errc() || error == std::errc::result_out_of_range) &&
         end == token.data() + token.size();
}

void requireNumbers(std::size_t line, const std::vector<std::string_view>& tokens) {
  for (const std::string_view token : tokens) {
    if (!isNumber(token)) {
      throw std::runtime_error("corrupt data: line " + std::to_string(line) + ": '" +
                               std::string(token.substr(0, 40)) + "' is not a number");
    }
  }
}

}  // namespace skelgraph::io_detail
