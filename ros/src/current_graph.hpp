#pragma once
// The graph the node answers from, with where its map came from.

#include "built_graph.hpp"

#include <cstddef>
#include <memory>
#include <string>

namespace skelgraph::ros_node {

struct CurrentGraph {
  std::shared_ptr<BuiltGraph> built;
  std::string frame_id;            ///< the map's frame: graph, markers and paths are in it
  std::string source;              ///< the map file, or the topic the cloud came from
  std::size_t skipped_points = 0;  ///< non-finite points dropped from a cloud
};

}  // namespace skelgraph::ros_node
