#pragma once
// The ROS side of the node: parameters in, maps in (a file at start-up, PointCloud2 on the
// map topic), the graph and its markers out, plan and save services. Building and planning
// are the library's (buildFromFile / buildFromPoints and GraphPlanner, via built_graph.hpp);
// this class only wires them to topics and services.

#include "build_queue.hpp"
#include "current_graph.hpp"
#include "node_config.hpp"

#include <nav_msgs/GetPlan.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Trigger.h>

#include <memory>
#include <mutex>
#include <string>

namespace skelgraph::ros_node {

class SkelgraphNode {
 public:
  /// Advertises everything, subscribes to the map topic and queues the map file (if any).
  SkelgraphNode(ros::NodeHandle nh, ros::NodeHandle private_nh, NodeConfig config);

 private:
  void onMap(const sensor_msgs::PointCloud2ConstPtr& msg);
  bool onPlan(nav_msgs::GetPlan::Request& request, nav_msgs::GetPlan::Response& response);
  bool onSave(std_srvs::Trigger::Request& request, std_srvs::Trigger::Response& response);
  /// Runs on the build queue's thread.
  void build(MapRequest request);
  void publish(const CurrentGraph& current);
  std::shared_ptr<const CurrentGraph> currentGraph() const;

  ros::NodeHandle nh_;
  ros::NodeHandle private_nh_;
  NodeConfig config_;
  ros::Publisher graph_pub_;
  ros::Publisher markers_pub_;
  ros::Publisher path_pub_;
  ros::Subscriber map_sub_;
  ros::ServiceServer plan_srv_;
  ros::ServiceServer save_srv_;

  /// ~online: the growing map's skeleton, used on the build queue's thread only.
  std::unique_ptr<OnlineGraphBuilder> online_;
  /// ~online: the frame of the growing map, its first increment's (or the map file's). Only
  /// onMap reads it after construction; roscpp runs a subscription's callbacks one at a time.
  std::string online_frame_;
  mutable std::mutex graph_mutex_;
  std::shared_ptr<const CurrentGraph> graph_;  ///< the last complete build; null before one
  /// Last member: destroyed first, so that a running build finishes while the rest exists.
  BuildQueue queue_;
};

}  // namespace skelgraph::ros_node
