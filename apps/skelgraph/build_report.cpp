#include "build_report.hpp"

#include "cli_common.hpp"

#include <unistd.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace skelgraph::cli {

std::function<void(const BuildProgress&)> progressPrinter() {
  if (verbosity() == Verbosity::Quiet || !isatty(STDERR_FILENO)) return {};
  return [](const BuildProgress& p) {
    std::fprintf(stderr, "\r  building: %zu nodes, %zu frontiers pending, %.1f s   ", p.nodes,
                 p.frontiers_pending, p.elapsed_s);
    std::fflush(stderr);
  };
}

std::string statsJson(const SkeletonGraph& graph) {
  nlohmann::ordered_json j;
  const GraphCounts c = graph.counts();
  j["counts"] = {{"nodes", c.nodes}, {"gates", c.gates}, {"edges", c.edges}};
  j["timings_s"] = nlohmann::ordered_json::object();
  for (const auto& [name, value] : graph.meta.timings_s) j["timings_s"][name] = value;
  j["complete"] = graph.meta.complete;
  return j.dump(2) + "\n";
}

void printSummary(const SkeletonGraph& graph, const std::string& output) {
  if (isatty(STDERR_FILENO) && verbosity() != Verbosity::Quiet) std::cerr << "\r\033[K";
  const GraphCounts c = graph.counts();
  std::ostringstream s;
  s << "skeleton: " << c.nodes << " nodes, " << c.gates << " gates, " << c.edges << " edges, "
    << graph.connectedComponents() << " component(s)";
  if (!graph.meta.complete) s << " (INCOMPLETE: a limit stopped the build)";
  s << "\ntimings:";
  for (const auto& [name, value] : graph.meta.timings_s) {
    s << " " << name << " " << std::fixed << std::setprecision(3) << value << " s";
  }
  s << "\nstart: " << formatVec3(graph.meta.start) << "\nwrote " << output;
  note(s.str());
  for (const auto& [name, value] : graph.meta.stats) {
    detail("  " + name + ": " + std::to_string(static_cast<long long>(value)));
  }
}

view::RebuiltPolyhedra rebuildPolyhedraReported(const SkeletonGraph& graph,
                                                const PointCloud& cloud) {
  note("rebuilding the skeleton for its polyhedra (graph files do not store them)...");
  const auto t0 = std::chrono::steady_clock::now();
  view::RebuiltPolyhedra rebuilt = view::rebuildPolyhedra(graph, cloud);
  char buf[200];
  std::snprintf(buf, sizeof buf, "polyhedra: %zu of %zu nodes (rebuilt in %.1f s)",
                rebuilt.polyhedra.size(), rebuilt.graph_nodes, secondsSince(t0));
  note(buf);
  if (rebuilt.polyhedra.size() < rebuilt.graph_nodes) {
    note(
        "warning: the rebuild differs from the graph (another map, version or a time "
        "limit?); only matching nodes get their polyhedron");
  }
  return rebuilt;
}

}  // namespace skelgraph::cli
