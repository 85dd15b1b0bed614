#pragma once
// Our own reading of a PLY header, for the same reason as pcd_header.hpp: PCL's PLY reader
// does not check a binary body against the element counts, so a truncated file is caught
// here, with a message that says what is wrong, before PCL reads it.

#include <cstddef>
#include <string>
#include <vector>

namespace skelgraph::io_detail {

struct PlyProperty {
  std::string name;
  std::string type;        ///< value type (canonical: int8 ... float64); for lists the item type
  std::string count_type;  ///< list length type; empty for a scalar property
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;
};

struct PlyHeader {
  std::string format;  ///< "ascii", "binary_little_endian" or "binary_big_endian"
  std::vector<PlyElement> elements;
  std::size_t data_offset = 0;
  std::size_t header_lines = 0;  ///< lines up to and including end_header

  /// The "vertex" element, or nullptr.
  const PlyElement* vertex() const;
  /// Number of faces (0 for a pure point cloud).
  std::size_t faces() const;
};

/// Parses the header; throws std::runtime_error("unreadable header: ...") if malformed.
PlyHeader readPlyHeader(const std::string& path);

/// Checks the body can hold every element the header promises (binary: a lower bound on the
/// byte count, exact for point clouds; ascii: one row per element, each with one number per
/// scalar property and a length and that many numbers per list). Throws if not.
void checkPlyBody(const PlyHeader& header, const std::string& path);

/// Byte size of a canonical PLY type name (0 if unknown).
std::size_t plyTypeBytes(const std::string& type);

}  // namespace skelgraph::io_detail
