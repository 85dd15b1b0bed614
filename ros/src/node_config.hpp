#pragma once
// The node's private parameters, read once at start-up into one value.

#include "built_graph.hpp"

#include <ros/node_handle.h>

#include <string>
#include <utility>
#include <vector>

namespace skelgraph::ros_node {

struct NodeConfig {
  std::string map_file;           ///< ~map_file: built at start-up when set
  std::string map_topic = "map";  ///< ~map_topic: sensor_msgs/PointCloud2 maps
  std::string frame_id = "map";   ///< ~frame_id: the frame of a map file (a cloud has its own)
  std::string preset;             ///< ~preset: "" = the maze defaults, as in the CLI
  /// The preset, then ~config (a YAML or JSON parameter file, as --config), then every
  /// ~<skeleton parameter>; ~bounds, ~start, ~threads, ~memory_limit_mb; the planner's
  /// ~clearance_weight, ~shortcut, ~margin.
  BuildSettings settings;
  /// ~online: each map on the topic (and the map file) is an increment of one growing map,
  /// kept by the online skeleton (needs ~bounds), instead of a whole map that replaces the
  /// last; ~online_engine (local or tiles), ~online_tile_size, ~online_voxel_size.
  bool online = false;
  OnlineSettings online_settings;
};

/// Reads the node's private parameters. Throws std::invalid_argument naming the parameter
/// (as ~name) for a value of the wrong type or out of range, or an unknown preset.
NodeConfig readNodeConfig(const ros::NodeHandle& private_nh);

/// Private parameters that are set but that the node does not read, each with the nearest
/// name it does read ("" if none is close): typos that would otherwise be ignored silently.
std::vector<std::pair<std::string, std::string>> unknownParameters(
    const ros::NodeHandle& private_nh);

}  // namespace skelgraph::ros_node
