#pragma once
// The self-contained HTML page of `skelgraph view`: three.js, the page's script and the data
// (map points downsampled to a budget, vertices, edges, path, polyhedra) in one file that
// opens from disk without a network.

#include "view_slice.hpp"

#include "skelgraph/graph.hpp"
#include "skelgraph/skeleton.hpp"
#include "skelgraph/types.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace skelgraph::view {

struct ViewInput {
  const SkeletonGraph* graph = nullptr;                    ///< required
  const PointCloud* cloud = nullptr;                       ///< may be null or empty
  std::vector<Vec3> path;                                  ///< waypoints; empty: no path layer
  const std::vector<NodePolyhedron>* polyhedra = nullptr;  ///< null: no polyhedra layer
  bool show_polyhedra = true;       ///< polyhedra layer on when the page opens
  std::size_t max_points = 200000;  ///< map points kept (a deterministic random subset)
  std::string title = "skelgraph view";
  std::string map_label;  ///< shown under the title (default: the graph's meta.map)
  /// The height band the page opens on (its sliders still reach every height); nullopt:
  /// all of them.
  std::optional<HeightSlice> slice;
};

/// The page. Throws std::invalid_argument without a graph or with max_points 0.
std::string makeViewHtml(const ViewInput& input);

/// Indices of `budget` of `count` items (all when count <= budget), ascending, chosen by a
/// fixed-seed selection sampling, so the same inputs give the same subset.
std::vector<std::size_t> sampleIndices(std::size_t count, std::size_t budget);

/// Standard base64 with padding.
std::string base64(std::string_view bytes);

}  // namespace skelgraph::view
