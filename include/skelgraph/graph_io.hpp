#pragma once
// Graph file formats. JSON is canonical and loads back losslessly.

#include "skelgraph/file_util.hpp"  // writeFileAtomically, which saveGraph uses
#include "skelgraph/graph.hpp"

#include <string>

namespace skelgraph {

/// Serialises to the skelgraph JSON format (see README "Graph file").
std::string graphToJson(const SkeletonGraph& graph, bool include_timings = true);

/// The file's "meta" object on one line (for formats that carry it as text, e.g. GraphML).
std::string graphMetaToJson(const SkeletonGraph& graph, bool include_timings = true);

/// Parses the JSON format; throws std::runtime_error saying what is wrong (missing fields,
/// dangling or duplicate ids, non-finite positions).
SkeletonGraph graphFromJson(const std::string& text);

/// File versions. Writing is atomic (temporary file, then rename).
void saveGraph(const SkeletonGraph& graph, const std::string& path, bool include_timings = true);
SkeletonGraph loadGraph(const std::string& path);

}  // namespace skelgraph
