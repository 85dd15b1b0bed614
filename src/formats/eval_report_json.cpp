// The evaluation report as JSON: one serialisation for `skelgraph eval --json` and the
// Python binding's evaluate() (which reads this text back).

#include "skelgraph/eval_report_json.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

namespace skelgraph {

namespace {

// NaN (an undefined fraction or median) becomes null.
nlohmann::ordered_json number(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json();
}

nlohmann::ordered_json pointJson(const Vec3& p) {
  return nlohmann::ordered_json::array({p.x(), p.y(), p.z()});
}

nlohmann::ordered_json offendersJson(const std::vector<Offender>& list, bool edges) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const Offender& o : list) {
    nlohmann::ordered_json j;
    j["id"] = o.id;
    if (edges) {
      j["source"] = o.source;
      j["target"] = o.target;
    }
    j["position"] = pointJson(o.position);
    j["clearance_m"] = o.clearance;
    out.push_back(std::move(j));
  }
  return out;
}

}  // namespace

std::string evalReportToJson(const EvalReport& r, int indent) {
  nlohmann::ordered_json j;
  j["margin_m"] = r.margin;
  j["grid_resolution_m"] = r.grid_resolution;
  j["counts"] = {{"nodes", r.nodes},
                 {"gates", r.gates},
                 {"edges", r.edges},
                 {"components", r.components},
                 {"largest_component", r.largest_component}};
  j["validity"] = {{"valid_vertex_fraction", number(r.valid_vertex_fraction)},
                   {"valid_edge_fraction", number(r.valid_edge_fraction)},
                   {"invalid_vertices", r.invalid_vertices},
                   {"invalid_edges", r.invalid_edges},
                   {"worst_vertices", offendersJson(r.worst_vertices, false)},
                   {"worst_edges", offendersJson(r.worst_edges, true)}};
  nlohmann::ordered_json uncovered = nlohmann::ordered_json::array();
  for (const Vec3& p : r.uncovered_examples) uncovered.push_back(pointJson(p));
  j["free_space"] = {{"grid_dims", r.grid_dims},
                     {"free_cells", r.grid_free_cells},
                     {"component_cells", r.component_cells},
                     {"inside_mode", r.inside},
                     {"inside_fraction", r.inside_fraction},
                     {"inside_cells", r.grid_inside_cells},
                     {"vertices_outside", r.vertices_outside},
                     {"outside_vertex_fraction", number(r.outside_vertex_fraction)},
                     {"outside_examples", r.outside_examples}};
  j["coverage"] = {{"fraction", number(r.coverage)},
                   {"samples", r.coverage_samples},
                   {"covered", r.covered_samples},
                   {"uncovered_examples", std::move(uncovered)}};
  nlohmann::ordered_json failures = nlohmann::ordered_json::object();
  for (const auto& [reason, count] : r.failures) failures[reason] = count;
  j["queries"] = {{"count", r.queries},
                  {"found", r.queries_found},
                  {"success_rate", number(r.success_rate)},
                  {"median_length_ratio", number(r.median_length_ratio)},
                  {"max_length_ratio", number(r.max_length_ratio)},
                  {"median_time_us", number(r.median_query_time_us)},
                  {"median_grid_time_us", number(r.median_grid_query_time_us)},
                  {"failures", std::move(failures)}};
  nlohmann::ordered_json worst = nlohmann::ordered_json::array();
  for (const auto& w : r.worst_queries) {
    worst.push_back({{"start", {w.start.x(), w.start.y(), w.start.z()}},
                     {"goal", {w.goal.x(), w.goal.y(), w.goal.z()}},
                     {"graph_length_m", w.graph_length_m},
                     {"grid_length_m", w.grid_length_m},
                     {"ratio", w.ratio}});
  }
  j["queries"]["worst"] = std::move(worst);
  nlohmann::ordered_json failed = nlohmann::ordered_json::array();
  for (const auto& f : r.failed_queries) {
    failed.push_back({{"start", {f.start.x(), f.start.y(), f.start.z()}},
                      {"goal", {f.goal.x(), f.goal.y(), f.goal.z()}},
                      {"reason", f.reason}});
  }
  j["queries"]["failed"] = std::move(failed);
  if (r.seam_tile_size > 0) {
    j["queries"]["seams"] = {{"tile_size_m", r.seam_tile_size},
                             {"count", r.seam_queries},
                             {"found", r.seam_queries_found},
                             {"success_rate", number(r.seam_success_rate)},
                             {"median_length_ratio", number(r.seam_median_length_ratio)},
                             {"within_tile_success_rate", number(r.within_tile_success_rate)}};
  }
  nlohmann::ordered_json timings = nlohmann::ordered_json::object();
  for (const auto& [phase, seconds] : r.timings_s) timings[phase] = seconds;
  j["timings_s"] = std::move(timings);
  return j.dump(indent);
}

}  // namespace skelgraph
