#include "skelgraph_node.hpp"

#include "cloud_points.hpp"
#include "graph_messages.hpp"

#include "skelgraph/memory_limit.hpp"

#include <cstdint>
#include <cstdio>
#include <exception>
#include <string>
#include <utility>

namespace skelgraph::ros_node {

namespace {

std::string formatPoint(const Vec3& p) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "(%.2f, %.2f, %.2f)", p.x(), p.y(), p.z());
  return buffer;
}

Vec3 position(const geometry_msgs::PoseStamped& pose) {
  return {pose.pose.position.x, pose.pose.position.y, pose.pose.position.z};
}

std::string buildSummary(const CurrentGraph& current) {
  const SkeletonGraph& graph = current.built->graph();
  const GraphCounts counts = graph.counts();
  const auto seconds = [&](const char* name) {
    for (const auto& [key, s] : graph.meta.timings_s) {
      if (key == name) return s;
    }
    return 0.0;
  };
  char buffer[320];
  std::snprintf(
      buffer, sizeof buffer,
      "%zu map points%s, built in %.2f s (load %.2f s, %s backend): %zu nodes, "
      "%zu gates, %zu edges, %zu components%s",
      current.built->mapPoints(),
      current.skipped_points > 0
          ? (" (" + std::to_string(current.skipped_points) + " non-finite skipped)").c_str()
          : "",
      seconds("total"), seconds("load"), graph.meta.backend.c_str(), counts.nodes, counts.gates,
      counts.edges, graph.connectedComponents(),
      graph.meta.complete ? "" : " (incomplete: a limit stopped the build)");
  return buffer;
}

// The local engine's increments go one by one, as replay applies scans: its graph depends on
// how they are grouped.
Waiting waitingFor(const OnlineGraphBuilder* online) {
  if (!online) return Waiting::Newest;
  return online->local() ? Waiting::InTurn : Waiting::Merged;
}

}  // namespace

SkelgraphNode::SkelgraphNode(ros::NodeHandle nh, ros::NodeHandle private_nh, NodeConfig config)
    : nh_(std::move(nh)),
      private_nh_(std::move(private_nh)),
      config_(std::move(config)),
      online_(config_.online
                  ? std::make_unique<OnlineGraphBuilder>(config_.settings, config_.online_settings)
                  : nullptr),
      queue_([this](MapRequest request) { build(std::move(request)); }, waitingFor(online_.get())) {
  // Latched: RViz or a planner started later still gets the last graph. Online, each
  // increment's graph goes out, so a subscriber slower than the updates still gets them all
  // (up to this many behind).
  constexpr std::uint32_t kGraphsQueued = 100;
  graph_pub_ = private_nh_.advertise<skelgraph_msgs::SkeletonGraph>(
      "graph", config_.online ? kGraphsQueued : 1, true);
  markers_pub_ = private_nh_.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
  path_pub_ = private_nh_.advertise<nav_msgs::Path>("path", 1, true);
  plan_srv_ = private_nh_.advertiseService("plan", &SkelgraphNode::onPlan, this);
  save_srv_ = private_nh_.advertiseService("save", &SkelgraphNode::onSave, this);
  // Whole maps: only the newest matters. Increments: each one is part of the map, none may
  // be dropped while the callbacks catch up.
  constexpr std::uint32_t kIncrementsQueued = 1000;
  map_sub_ = nh_.subscribe(config_.map_topic, config_.online ? kIncrementsQueued : 1,
                           &SkelgraphNode::onMap, this);
  ROS_INFO_STREAM("skelgraph: preset "
                  << (config_.preset.empty() ? "(maze defaults)" : config_.preset) << ", maps from "
                  << (config_.map_file.empty() ? "" : config_.map_file + " and ") << "topic "
                  << map_sub_.getTopic()
                  << (online_ ? std::string(" (online, ") + config_.online_settings.engine +
                                    " engine: each map is an increment of one growing map)"
                              : std::string()));
  if (online_ && config_.settings.start) {
    ROS_WARN(
        "skelgraph: ~start is not used online: the online skeleton chooses its root as "
        "replay does");
  }
  if (!config_.map_file.empty()) {
    if (online_) online_frame_ = config_.frame_id;
    MapRequest request;
    request.file = config_.map_file;
    request.frame_id = config_.frame_id;
    request.source = config_.map_file;
    queue_.submit(std::move(request));
  }
}

void SkelgraphNode::onMap(const sensor_msgs::PointCloud2ConstPtr& msg) {
  const std::string topic = map_sub_.getTopic();
  CloudPoints points;
  try {
    points = cloudPoints(*msg);
  } catch (const std::exception& e) {
    ROS_ERROR_STREAM("skelgraph: map on " << topic << " refused: " << e.what());
    return;
  }
  if (points.cloud.empty()) {
    ROS_ERROR_STREAM("skelgraph: map on " << topic << " refused: the map has no points ("
                                          << points.skipped << " non-finite skipped)");
    return;
  }
  MapRequest request;
  request.cloud = std::move(points.cloud);
  request.skipped_points = points.skipped;
  request.frame_id = msg->header.frame_id.empty() ? config_.frame_id : msg->header.frame_id;
  request.source = topic;
  if (online_) {
    // One growing map, in one frame: the node does not transform.
    if (online_frame_.empty()) online_frame_ = request.frame_id;
    if (request.frame_id != online_frame_) {
      ROS_ERROR_STREAM("skelgraph: increment on " << topic << " refused: it is in frame '"
                                                  << request.frame_id << "', the growing map in '"
                                                  << online_frame_
                                                  << "' (the node does not transform)");
      return;
    }
  }
  ROS_INFO_STREAM("skelgraph: map on " << topic << " (" << request.cloud.size() << " points), "
                                       << (online_ ? "updating" : "building"));
  const Submitted done = queue_.submit(std::move(request));
  switch (done.action) {
    case Submitted::Action::Replaced:
      ROS_INFO("skelgraph: a newer map replaced one still waiting to be built");
      break;
    case Submitted::Action::Merged:
      ROS_INFO("skelgraph: the increment joins one still waiting to be added");
      break;
    case Submitted::Action::Queued:
      if (done.ahead > 0) ROS_INFO_STREAM("skelgraph: the increment waits behind " << done.ahead);
      break;
  }
}

void SkelgraphNode::build(MapRequest request) {
  const std::string keeping =
      currentGraph() ? "; still answering from the previous graph" : "; no graph yet";
  try {
    auto current = std::make_shared<CurrentGraph>();
    if (online_) {
      current->built = request.file.empty() ? online_->add(request.cloud, request.source)
                                            : online_->addFile(request.file);
    } else {
      current->built = request.file.empty() ? buildGraphFromPoints(std::move(request.cloud),
                                                                   config_.settings, request.source)
                                            : buildGraphFromFile(request.file, config_.settings);
    }
    current->frame_id = request.frame_id;
    current->source = request.source;
    current->skipped_points = request.skipped_points;
    for (const std::string& note : current->built->notes()) {
      ROS_INFO_STREAM("skelgraph: " << note);
    }
    {
      const std::lock_guard<std::mutex> lock(graph_mutex_);
      graph_ = current;
    }
    ROS_INFO_STREAM("skelgraph: " << request.source << ": " << buildSummary(*current));
    publish(*current);
  } catch (const MemoryLimitError& e) {
    ROS_ERROR_STREAM("skelgraph: map " << request.source << " refused: " << e.what()
                                       << " (~memory_limit_mb)" << keeping);
  } catch (const std::exception& e) {
    ROS_ERROR_STREAM("skelgraph: map " << request.source << " refused: " << e.what() << keeping);
  }
}

void SkelgraphNode::publish(const CurrentGraph& current) {
  std_msgs::Header header;
  header.stamp = ros::Time::now();
  header.frame_id = current.frame_id;
  graph_pub_.publish(graphMessage(current, config_.preset, header));
  markers_pub_.publish(graphMarkers(current.built->graph(), header));
}

std::shared_ptr<const CurrentGraph> SkelgraphNode::currentGraph() const {
  const std::lock_guard<std::mutex> lock(graph_mutex_);
  return graph_;
}

bool SkelgraphNode::onPlan(nav_msgs::GetPlan::Request& request,
                           nav_msgs::GetPlan::Response& response) {
  const Vec3 start = position(request.start);
  const Vec3 goal = position(request.goal);
  const std::string query = "plan " + formatPoint(start) + " -> " + formatPoint(goal);
  // A request that cannot be answered gets an empty path (the service call itself succeeds,
  // as nav_msgs/GetPlan clients expect) and one log line with the reason.
  const std::shared_ptr<const CurrentGraph> state = currentGraph();
  response.plan.header.stamp = ros::Time::now();
  if (!state) {
    response.plan.header.frame_id = config_.frame_id;
    ROS_WARN_STREAM("skelgraph: " << query << ": no path (no graph yet)");
    path_pub_.publish(response.plan);
    return true;
  }
  response.plan.header.frame_id = state->frame_id;
  for (const auto* pose : {&request.start, &request.goal}) {
    const std::string& frame = pose->header.frame_id;
    if (!frame.empty() && frame != state->frame_id) {
      ROS_WARN_STREAM("skelgraph: " << query << ": no path (a pose is in frame '" << frame
                                    << "', the graph in '" << state->frame_id
                                    << "'; the node does not transform)");
      path_pub_.publish(response.plan);
      return true;
    }
  }
  const PlanAnswer result = state->built->plan(start, goal);
  if (result.found) {
    response.plan = pathMessage(result.waypoints, response.plan.header);
    ROS_INFO("skelgraph: %s: %.2f m, %zu waypoints, %.0f us", query.c_str(), result.length_m,
             result.waypoints.size(), result.time_us);
  } else {
    ROS_WARN_STREAM("skelgraph: " << query << ": no path (" << result.reason
                                  << "): " << result.message);
  }
  path_pub_.publish(response.plan);
  return true;
}

bool SkelgraphNode::onSave(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response) {
  // Read at each call, so that `rosparam set ~save_path ...` picks the next file.
  std::string path = "skelgraph_graph.json";
  const bool path_read =
      !private_nh_.hasParam("save_path") || private_nh_.getParam("save_path", path);
  const std::shared_ptr<const CurrentGraph> state = currentGraph();
  if (!path_read) {
    response.success = false;
    response.message = "~save_path: expected a path";
  } else if (!state) {
    response.success = false;
    response.message = "no graph yet";
  } else {
    try {
      state->built->save(path);
      response.success = true;
      response.message = "wrote " + path + " (" +
                         std::to_string(state->built->graph().vertices.size()) + " vertices, " +
                         std::to_string(state->built->graph().edges.size()) + " edges)";
    } catch (const std::exception& e) {
      response.success = false;
      response.message = e.what();
    }
  }
  if (response.success) {
    ROS_INFO_STREAM("skelgraph: save: " << response.message);
  } else {
    ROS_WARN_STREAM("skelgraph: save refused: " << response.message);
  }
  return true;
}

}  // namespace skelgraph::ros_node
