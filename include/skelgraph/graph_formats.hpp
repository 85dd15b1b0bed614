#pragma once
// Graph files besides the canonical JSON: GraphML for graph tools (networkx, Gephi) and line
// sets (vertices and edges) for mesh and point-cloud viewers (MeshLab, CloudCompare,
// Blender). The format is named, or told by the file's extension.

#include "skelgraph/graph.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace skelgraph {

enum class GraphFormat { Json, GraphMl, Ply, Obj };

/// "json", "graphml", "ply", "obj".
const char* toString(GraphFormat format);

/// All formats, in the order they are listed in messages.
std::vector<GraphFormat> graphFormats();

/// The format for `path`: `format_name` when it is not empty (case-insensitive), else the
/// file's extension (.json, .graphml, .ply, .obj). Throws std::invalid_argument naming the
/// file or the name and listing the formats when neither tells.
GraphFormat chooseGraphFormat(const std::string& path, std::string_view format_name = {});

/// GraphML (undirected): node id "n<i>" with data x, y, z, kind ("node"/"gate"), clearance;
/// edge data length; graph data map, complete, version and meta (the JSON file's meta
/// object as JSON text). Doubles in shortest round-trip form, so readers get them exactly.
std::string graphToGraphMl(const SkeletonGraph& graph, bool include_timings = true);

/// ASCII PLY line set: element vertex (float x, y, z, clearance; uchar kind: 0 node,
/// 1 gate) and element edge (int vertex1, vertex2), as MeshLab and CloudCompare read it.
std::string graphToPly(const SkeletonGraph& graph);

/// Wavefront OBJ line set: one `v x y z` per vertex, one `l a b` (1-based) per edge.
std::string graphToObj(const SkeletonGraph& graph);

/// The file text in `format`; include_timings applies to JSON and GraphML.
std::string graphToText(const SkeletonGraph& graph, GraphFormat format,
                        bool include_timings = true);

/// Writes `graph` to `path` in `format`, atomically. Errors start with the path.
void saveGraphAs(const SkeletonGraph& graph, const std::string& path, GraphFormat format,
                 bool include_timings = true);

}  // namespace skelgraph
