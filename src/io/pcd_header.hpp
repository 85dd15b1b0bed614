#pragma once
// Our own reading of a PCD header. PCL's reader trusts the header: given a binary body shorter
// than POINTS promises it reads past the end of its memory map (garbage or a crash), so we
// parse the header first and check the body's size against it before PCL sees the file.

#include <cstddef>
#include <string>
#include <vector>

namespace skelgraph::io_detail {

struct PcdField {
  std::string name;
  std::size_t size = 0;   ///< bytes per element (1, 2, 4 or 8)
  char type = 'F';        ///< 'F' float, 'I' signed, 'U' unsigned
  std::size_t count = 1;  ///< elements per point
};

struct PcdHeader {
  std::vector<PcdField> fields;
  std::size_t points = 0;
  std::string encoding;          ///< "ascii", "binary" or "binary_compressed"
  std::size_t data_offset = 0;   ///< byte offset of the body (just after the DATA line)
  std::size_t header_lines = 0;  ///< lines up to and including the DATA line

  std::size_t pointBytes() const;
};

/// Parses the header. Throws std::runtime_error("unreadable header: ...") on anything that is
/// not a well-formed PCD header. The message does not name the file; the caller adds it.
PcdHeader readPcdHeader(const std::string& path);

/// Checks that the body holds at least `points` points (binary: byte count; compressed: the
/// block sizes; ascii: `points` rows of exactly one number per field element). Throws
/// std::runtime_error if not.
void checkPcdBody(const PcdHeader& header, const std::string& path);

}  // namespace skelgraph::io_detail
