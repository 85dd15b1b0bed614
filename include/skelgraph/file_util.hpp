#pragma once
// Small helpers for file names and file writes, shared by every layer (core library, map
// loaders, command-line tool, Python module).

#include <string>
#include <string_view>

namespace skelgraph {

/// `text` with ASCII letters lower-cased (other bytes, UTF-8 included, unchanged).
std::string toLowerAscii(std::string_view text);

/// The extension of `path` with its dot, lower-cased: "map.PCD" -> ".pcd"; "" if none.
/// Formats are chosen by extension, and "MAP.PLY" is as much a PLY file as "map.ply".
std::string lowercaseExtension(const std::string& path);

/// Writes `content` to `path` atomically: a temporary file beside it, then rename, so a
/// failure never leaves a partial file and a reader never sees one. Throws
/// std::runtime_error naming `path` and the reason.
void writeFileAtomically(const std::string& path, std::string_view content);

}  // namespace skelgraph
