#include "graph_messages.hpp"

#include "current_graph.hpp"

#include <string_view>

namespace skelgraph::ros_node {

namespace {

geometry_msgs::Point point(const Vec3& p) {
  geometry_msgs::Point msg;
  msg.x = p.x();
  msg.y = p.y();
  msg.z = p.z();
  return msg;
}

double timing(const GraphMeta& meta, std::string_view name) {
  for (const auto& [key, seconds] : meta.timings_s) {
    if (key == name) return seconds;
  }
  return 0;
}

std_msgs::ColorRGBA colour(float r, float g, float b) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = 1;
  return c;
}

visualization_msgs::Marker marker(const std_msgs::Header& header, const std::string& ns, int type,
                                  double scale, const std_msgs::ColorRGBA& c) {
  visualization_msgs::Marker m;
  m.header = header;
  m.ns = ns;
  m.id = 0;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1;
  m.scale.x = m.scale.y = m.scale.z = scale;
  m.color = c;
  return m;
}

}  // namespace

skelgraph_msgs::SkeletonGraph graphMessage(const CurrentGraph& current, const std::string& preset,
                                           const std_msgs::Header& header) {
  const SkeletonGraph& graph = current.built->graph();
  skelgraph_msgs::SkeletonGraph msg;
  msg.header = header;
  msg.vertices.reserve(graph.vertices.size());
  for (const Vertex& v : graph.vertices) {
    skelgraph_msgs::SkeletonVertex vertex;
    vertex.kind = v.kind == VertexKind::Gate ? skelgraph_msgs::SkeletonVertex::GATE
                                             : skelgraph_msgs::SkeletonVertex::NODE;
    vertex.position = point(v.position);
    vertex.clearance = v.clearance;
    msg.vertices.push_back(vertex);
  }
  msg.edges.reserve(graph.edges.size());
  for (const Edge& e : graph.edges) {
    skelgraph_msgs::SkeletonEdge edge;
    edge.source = e.source;
    edge.target = e.target;
    edge.length = e.length;
    msg.edges.push_back(edge);
  }
  const GraphCounts counts = graph.counts();
  skelgraph_msgs::BuildStats& stats = msg.stats;
  stats.map = current.source;
  stats.preset = preset;
  stats.backend = graph.meta.backend;
  stats.map_points = static_cast<std::uint32_t>(current.built->mapPoints());
  stats.nodes = static_cast<std::uint32_t>(counts.nodes);
  stats.gates = static_cast<std::uint32_t>(counts.gates);
  stats.edges = static_cast<std::uint32_t>(counts.edges);
  stats.components = static_cast<std::uint32_t>(graph.connectedComponents());
  stats.complete = graph.meta.complete;
  stats.bounds_min = point(graph.meta.bounds.min);
  stats.bounds_max = point(graph.meta.bounds.max);
  stats.start = point(graph.meta.start);
  stats.load_time_s = timing(graph.meta, "load");
  stats.build_time_s = timing(graph.meta, "total");
  return msg;
}

visualization_msgs::MarkerArray graphMarkers(const SkeletonGraph& graph,
                                             const std_msgs::Header& header) {
  using visualization_msgs::Marker;
  Marker nodes = marker(header, "nodes", Marker::SPHERE_LIST, 0.25, colour(0.1f, 0.4f, 1.0f));
  Marker gates = marker(header, "gates", Marker::SPHERE_LIST, 0.15, colour(1.0f, 0.6f, 0.0f));
  Marker edges = marker(header, "edges", Marker::LINE_LIST, 0.04, colour(0.2f, 0.8f, 0.3f));
  for (const Vertex& v : graph.vertices) {
    (v.kind == VertexKind::Gate ? gates : nodes).points.push_back(point(v.position));
  }
  edges.points.reserve(2 * graph.edges.size());
  for (const Edge& e : graph.edges) {
    edges.points.push_back(point(graph.vertices[e.source].position));
    edges.points.push_back(point(graph.vertices[e.target].position));
  }
  visualization_msgs::MarkerArray array;
  array.markers = {nodes, gates, edges};
  return array;
}

nav_msgs::Path pathMessage(const std::vector<Vec3>& waypoints, const std_msgs::Header& header) {
  nav_msgs::Path path;
  path.header = header;
  path.poses.reserve(waypoints.size());
  for (const Vec3& w : waypoints) {
    geometry_msgs::PoseStamped pose;
    pose.header = header;
    pose.pose.position = point(w);
    pose.pose.orientation.w = 1;
    path.poses.push_back(pose);
  }
  return path;
}

}  // namespace skelgraph::ros_node
