// skelgraph_node: builds the skeleton graph of a map (a file, or PointCloud2 on ~map_topic),
// publishes it (~graph, ~markers) and plans on it (~plan). See README.md, "ROS".

#include "node_config.hpp"
#include "skelgraph_node.hpp"

#include <ros/ros.h>

#include <cstdio>
#include <exception>
#include <memory>

int main(int argc, char** argv) {
  // rosconsole writes INFO lines to stdout: line-buffered, they reach a log file or a pipe
  // (systemd, a test) when they happen, not when the buffer fills.
  std::setvbuf(stdout, nullptr, _IOLBF, BUFSIZ);
  ros::init(argc, argv, "skelgraph");
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  skelgraph::ros_node::NodeConfig config;
  try {
    config = skelgraph::ros_node::readNodeConfig(private_nh);
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM("skelgraph: " << e.what());
    return 2;
  }
  for (const auto& [name, nearest] : skelgraph::ros_node::unknownParameters(private_nh)) {
    ROS_WARN_STREAM("skelgraph: unknown parameter ~"
                    << name << (nearest.empty() ? "" : " (did you mean ~" + nearest + "?)")
                    << ", ignored");
  }
  std::unique_ptr<skelgraph::ros_node::SkelgraphNode> node;
  try {
    node = std::make_unique<skelgraph::ros_node::SkelgraphNode>(nh, private_nh, std::move(config));
  } catch (const std::exception& e) {  // settings the online skeleton refuses
    ROS_FATAL_STREAM("skelgraph: " << e.what());
    return 2;
  }
  // Two threads: a plan may wait on the planner while a save or a new map is answered.
  ros::AsyncSpinner spinner(2);
  spinner.start();
  ros::waitForShutdown();
  return 0;
}
