#include "io/text_lines.hpp"

#include <array>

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

}  // namespace skelgraph::io_detail
