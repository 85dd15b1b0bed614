#pragma once
// The library's graph and paths as ROS messages: the graph itself (skelgraph/SkeletonGraph),
// RViz markers for it, and nav_msgs/Path for a plan.

#include "skelgraph/graph.hpp"
#include "skelgraph_msgs/SkeletonGraph.h"

#include <nav_msgs/Path.h>
#include <std_msgs/Header.h>
#include <visualization_msgs/MarkerArray.h>

#include <string>
#include <vector>

namespace skelgraph::ros_node {

struct CurrentGraph;

/// Vertices, edges and build statistics of the current graph.
skelgraph_msgs::SkeletonGraph graphMessage(const CurrentGraph& current, const std::string& preset,
                                           const std_msgs::Header& header);

/// Three markers: nodes (spheres), gates (smaller spheres, another colour), edges (lines).
visualization_msgs::MarkerArray graphMarkers(const SkeletonGraph& graph,
                                             const std_msgs::Header& header);

/// The waypoints as poses (orientation: identity), empty for no waypoints.
nav_msgs::Path pathMessage(const std::vector<Vec3>& waypoints, const std_msgs::Header& header);

}  // namespace skelgraph::ros_node
