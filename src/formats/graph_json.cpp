// The skelgraph JSON graph file: writer, validating reader, and atomic file writes.
//
// Layout: top-level keys in a fixed order, one vertex or edge per line (compact, so large
// graphs stay diff-able and small), and "meta" with one key per line. Numbers use
// nlohmann's shortest round-trip form, so writing the same graph twice gives the same bytes
// and reading a file back gives the same doubles.
//
// The reader accepts vertices in any order as long as their ids are exactly 0..N-1 once
// each, and stores vertex i at index i. Edges may list either end first; they are stored
// with source < target. A missing edge "length" is computed from the positions, and a
// missing "meta" (or any meta field) keeps GraphMeta's default.

#include "skelgraph/graph_io.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace skelgraph {
namespace {

using Json = nlohmann::ordered_json;

constexpr int kFormatVersion = 1;

// Coordinates beyond this (m) are refused, as the map loaders refuse them: no map the
// library accepts has them, so they are corruption (and would blow up grids over the graph).
constexpr double kMaxCoordinate = 1e6;

[[noreturn]] void fail(const std::string& message) {
  throw std::runtime_error(message);
}

/// "vertex 3: ..." / "edge 7: ...", numbered by position in the file's array.
[[noreturn]] void failAt(const char* what, std::size_t index, const std::string& message) {
  fail(std::string(what) + " " + std::to_string(index) + ": " + message);
}

// ---------------------------------------------------------------- writing

double finiteOrFail(double value, const std::string& what) {
  // JSON has no NaN/inf (nlohmann would write null), and the reader rejects them: refuse to
  // write a file that cannot be read back.
  if (!std::isfinite(value)) fail("cannot write graph: " + what + " is not finite");
  return value;
}

Json vec3Json(const Vec3& v, const std::string& what) {
  return Json::array(
      {finiteOrFail(v.x(), what), finiteOrFail(v.y(), what), finiteOrFail(v.z(), what)});
}

Json numbersJson(const std::vector<std::pair<std::string, double>>& values,
                 const std::string& what) {
  Json object = Json::object();
  for (const auto& [name, value] : values) object[name] = finiteOrFail(value, what + "." + name);
  return object;
}

Json metaJson(const SkeletonGraph& graph, bool include_timings) {
  const GraphMeta& meta = graph.meta;
  Json j = Json::object();
  j["map"] = meta.map;
  if (!meta.backend.empty()) j["backend"] = meta.backend;
  j["bounds"] = {{"min", vec3Json(meta.bounds.min, "meta.bounds.min")},
                 {"max", vec3Json(meta.bounds.max, "meta.bounds.max")}};
  j["start"] = vec3Json(meta.start, "meta.start");
  Json params = Json::object();
  for (const auto& [name, text] : meta.params) {
    try {
      params[name] = Json::parse(text);
    } catch (const nlohmann::json::parse_error&) {
      fail("cannot write graph: meta.params." + name + " = '" + text + "' is not JSON text");
    }
  }
  j["params"] = std::move(params);
  const GraphCounts counts = graph.counts();
  j["counts"] = {{"nodes", counts.nodes}, {"gates", counts.gates}, {"edges", counts.edges}};
  if (include_timings) j["timings_s"] = numbersJson(meta.timings_s, "meta.timings_s");
  j["stats"] = numbersJson(meta.stats, "meta.stats");
  j["complete"] = meta.complete;
  j["version"] = meta.version;
  return j;
}

// Invalid UTF-8 (say, a Latin-1 map path) is replaced rather than failing the whole save.
std::string dumpCompact(const Json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

// Objects one key per line, everything else (arrays, numbers, strings) compact on its line:
// "min": [0.0, 1.5, 2.0] reads better than one number per line, as dump(1) would do.
void appendReadable(std::string& out, const Json& j, std::size_t depth) {
  if (!j.is_object() || j.empty()) {
    out += dumpCompact(j);
    return;
  }
  out += "{";
  bool first = true;
  for (const auto& [key, value] : j.items()) {
    out += first ? "\n" : ",\n";
    first = false;
    out.append(depth + 1, ' ');
    out += dumpCompact(Json(key)) + ": ";
    appendReadable(out, value, depth + 1);
  }
  out += "\n";
  out.append(depth, ' ');
  out += "}";
}

// ---------------------------------------------------------------- reading

bool readFinite(const Json& j, double& out) {
  if (!j.is_number()) return false;
  out = j.get<double>();
  return std::isfinite(out);
}

bool readVec3(const Json& j, Vec3& out) {
  if (!j.is_array() || j.size() != 3) return false;
  for (int i = 0; i < 3; ++i) {
    if (!readFinite(j[static_cast<std::size_t>(i)], out[i])) return false;
  }
  return true;
}

// An id: a non-negative JSON integer (3.0 is refused: ids are never computed).
bool readIndex(const Json& j, std::uint64_t& out) {
  if (j.is_number_unsigned()) {
    out = j.get<std::uint64_t>();
    return true;
  }
  return false;
}

std::string describe(const Json& j) {
  return dumpCompact(j).substr(0, 60);
}

const Json* findKey(const Json& object, const char* key) {
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

const Json& requireKey(const Json& object, const char* key, const std::string& where) {
  const Json* value = findKey(object, key);
  if (value == nullptr) fail(where + ": missing \"" + key + "\"");
  return *value;
}

void checkHeader(const Json& root) {
  if (!root.is_object()) fail("a skelgraph graph file must be a JSON object");
  const Json& format = requireKey(root, "format", "graph file");
  if (format != "skelgraph") {
    fail("not a skelgraph graph file: \"format\" is " + describe(format) +
         " (expected \"skelgraph\")");
  }
  const Json& version = requireKey(root, "version", "graph file");
  if (!version.is_number_integer() || version.get<std::int64_t>() != kFormatVersion) {
    fail("unsupported graph format \"version\" " + describe(version) + " (this build reads " +
         std::to_string(kFormatVersion) + ")");
  }
  if (const Json* units = findKey(root, "units"); units != nullptr && *units != "m") {
    fail("unsupported \"units\" " + describe(*units) + " (expected \"m\")");
  }
}

std::vector<Vertex> readVertices(const Json& root) {
  const Json& list = requireKey(root, "vertices", "graph file");
  if (!list.is_array()) fail("\"vertices\" must be an array");
  const std::size_t n = list.size();
  if (n > std::numeric_limits<std::uint32_t>::max()) fail("too many vertices for 32-bit ids");
  std::vector<Vertex> vertices(n);
  std::vector<bool> seen(n, false);
  for (std::size_t k = 0; k < n; ++k) {
    const Json& j = list[k];
    if (!j.is_object()) failAt("vertex", k, "must be an object");
    const Json* id_json = findKey(j, "id");
    std::uint64_t id = 0;
    if (id_json == nullptr) failAt("vertex", k, "missing \"id\"");
    if (!readIndex(*id_json, id)) failAt("vertex", k, "\"id\" must be a non-negative integer");
    if (id >= n) {
      failAt("vertex", k,
             "id " + std::to_string(id) + " is out of range: ids must be 0.." +
                 std::to_string(n - 1) + " for " + std::to_string(n) + " vertices");
    }
    if (seen[id]) failAt("vertex", k, "duplicate id " + std::to_string(id));
    seen[id] = true;
    Vertex& v = vertices[id];
    const Json* kind = findKey(j, "kind");
    if (kind == nullptr) failAt("vertex", k, "missing \"kind\"");
    if (*kind == "node") {
      v.kind = VertexKind::Node;
    } else if (*kind == "gate") {
      v.kind = VertexKind::Gate;
    } else {
      failAt("vertex", k, "\"kind\" is " + describe(*kind) + " (expected \"node\" or \"gate\")");
    }
    const Json* position = findKey(j, "position");
    if (position == nullptr) failAt("vertex", k, "missing \"position\"");
    if (!readVec3(*position, v.position)) {
      failAt("vertex", k,
             "\"position\" must be an array of 3 finite numbers, got " + describe(*position));
    }
    if (v.position.cwiseAbs().maxCoeff() > kMaxCoordinate) {
      failAt("vertex", k, "\"position\" " + describe(*position) + " lies beyond 1e6 m");
    }
    const Json* clearance = findKey(j, "clearance");
    if (clearance == nullptr) failAt("vertex", k, "missing \"clearance\"");
    if (!readFinite(*clearance, v.clearance)) {
      failAt("vertex", k, "\"clearance\" must be a finite number, got " + describe(*clearance));
    }
  }
  // n entries with unique ids below n: every id 0..n-1 is present.
  return vertices;
}

std::vector<Edge> readEdges(const Json& root, const std::vector<Vertex>& vertices) {
  const Json& list = requireKey(root, "edges", "graph file");
  if (!list.is_array()) fail("\"edges\" must be an array");
  std::vector<Edge> edges;
  edges.reserve(list.size());
  std::unordered_map<std::uint64_t, std::size_t> first_index;
  first_index.reserve(list.size());
  for (std::size_t k = 0; k < list.size(); ++k) {
    const Json& j = list[k];
    if (!j.is_object()) failAt("edge", k, "must be an object");
    std::uint64_t ends[2] = {0, 0};
    const char* names[2] = {"source", "target"};
    for (int side = 0; side < 2; ++side) {
      const Json* end = findKey(j, names[side]);
      if (end == nullptr) failAt("edge", k, std::string("missing \"") + names[side] + "\"");
      if (!readIndex(*end, ends[side])) {
        failAt("edge", k,
               std::string("\"") + names[side] + "\" must be a non-negative integer, got " +
                   describe(*end));
      }
      if (ends[side] >= vertices.size()) {
        failAt("edge", k,
               std::string(names[side]) + " " + std::to_string(ends[side]) +
                   " does not name a vertex");
      }
    }
    if (ends[0] == ends[1]) failAt("edge", k, "self loop on vertex " + std::to_string(ends[0]));
    Edge e;
    e.source = static_cast<std::uint32_t>(std::min(ends[0], ends[1]));
    e.target = static_cast<std::uint32_t>(std::max(ends[0], ends[1]));
    if (const Json* length = findKey(j, "length"); length != nullptr) {
      if (!readFinite(*length, e.length) || e.length < 0) {
        failAt("edge", k,
               "\"length\" must be a finite non-negative number, got " + describe(*length));
      }
    } else {
      e.length = (vertices[e.source].position - vertices[e.target].position).norm();
    }
    const std::uint64_t key = (static_cast<std::uint64_t>(e.source) << 32) | e.target;
    if (const auto [it, inserted] = first_index.emplace(key, k); !inserted) {
      failAt("edge", k,
             "duplicates edge " + std::to_string(it->second) + " {" + std::to_string(e.source) +
                 ", " + std::to_string(e.target) + "}");
    }
    edges.push_back(e);
  }
  return edges;
}

std::vector<std::pair<std::string, double>> readNumbers(const Json& object,
                                                        const std::string& where) {
  if (!object.is_object()) fail(where + " must be an object");
  std::vector<std::pair<std::string, double>> values;
  for (const auto& [name, value] : object.items()) {
    double number = 0;
    if (!readFinite(value, number)) {
      fail(where + "." + name + " must be a finite number, got " + describe(value));
    }
    values.emplace_back(name, number);
  }
  return values;
}

Vec3 readMetaVec3(const Json& j, const std::string& where) {
  Vec3 v;
  if (!readVec3(j, v)) fail(where + " must be an array of 3 finite numbers, got " + describe(j));
  return v;
}

std::string readMetaString(const Json& j, const std::string& where) {
  if (!j.is_string()) fail(where + " must be a string, got " + describe(j));
  return j.get<std::string>();
}

GraphMeta readMeta(const Json& root, const SkeletonGraph& graph) {
  GraphMeta meta;
  const Json* j = findKey(root, "meta");
  if (j == nullptr) return meta;
  if (!j->is_object()) fail("\"meta\" must be an object");
  if (const Json* v = findKey(*j, "map")) meta.map = readMetaString(*v, "meta.map");
  if (const Json* v = findKey(*j, "backend")) meta.backend = readMetaString(*v, "meta.backend");
  if (const Json* bounds = findKey(*j, "bounds")) {
    if (!bounds->is_object()) fail("meta.bounds must be an object with \"min\" and \"max\"");
    meta.bounds.min = readMetaVec3(requireKey(*bounds, "min", "meta.bounds"), "meta.bounds.min");
    meta.bounds.max = readMetaVec3(requireKey(*bounds, "max", "meta.bounds"), "meta.bounds.max");
    if ((meta.bounds.min.array() > meta.bounds.max.array()).any()) {
      fail("meta.bounds are inverted: min " + describe(requireKey(*bounds, "min", "")) +
           " lies above max " + describe(requireKey(*bounds, "max", "")) + " on some axis");
    }
    if (meta.bounds.min.cwiseAbs().maxCoeff() > kMaxCoordinate ||
        meta.bounds.max.cwiseAbs().maxCoeff() > kMaxCoordinate) {
      fail("meta.bounds reach beyond 1e6 m");
    }
  }
  if (const Json* v = findKey(*j, "start")) meta.start = readMetaVec3(*v, "meta.start");
  if (const Json* params = findKey(*j, "params")) {
    if (!params->is_object()) fail("meta.params must be an object");
    for (const auto& [name, value] : params->items()) {
      if (!value.is_primitive() || value.is_null()) {
        fail("meta.params." + name + " must be a number, bool or string, got " + describe(value));
      }
      meta.params.emplace_back(name, dumpCompact(value));
    }
  }
  // Counts are derived, not stored; a mismatch means the file was truncated or hand-edited.
  if (const Json* counts = findKey(*j, "counts")) {
    if (!counts->is_object()) fail("meta.counts must be an object");
    const GraphCounts actual = graph.counts();
    const std::pair<const char*, std::size_t> expected[] = {
        {"nodes", actual.nodes}, {"gates", actual.gates}, {"edges", actual.edges}};
    for (const auto& [name, count] : expected) {
      const Json* v = findKey(*counts, name);
      if (v == nullptr) continue;
      std::uint64_t stated = 0;
      if (!readIndex(*v, stated) || stated != count) {
        fail(std::string("meta.counts.") + name + " is " + describe(*v) + " but the file has " +
             std::to_string(count));
      }
    }
  }
  if (const Json* v = findKey(*j, "timings_s")) meta.timings_s = readNumbers(*v, "meta.timings_s");
  if (const Json* v = findKey(*j, "stats")) meta.stats = readNumbers(*v, "meta.stats");
  if (const Json* v = findKey(*j, "complete")) {
    if (!v->is_boolean()) fail("meta.complete must be true or false, got " + describe(*v));
    meta.complete = v->get<bool>();
  }
  if (const Json* v = findKey(*j, "version")) meta.version = readMetaString(*v, "meta.version");
  return meta;
}

std::string errnoText() {
  return std::strerror(errno);
}

}  // namespace

std::string graphToJson(const SkeletonGraph& graph, bool include_timings) {
  std::string out =
      "{\n \"format\": \"skelgraph\",\n \"version\": " + std::to_string(kFormatVersion) +
      ",\n \"units\": \"m\",\n \"vertices\": [";
  for (std::size_t i = 0; i < graph.vertices.size(); ++i) {
    const Vertex& v = graph.vertices[i];
    // Checked here rather than in vec3Json so no message is built for valid vertices.
    if (!v.position.allFinite() || !std::isfinite(v.clearance)) {
      failAt("cannot write graph: vertex", i, "position or clearance is not finite");
    }
    Json j = Json::object();
    j["id"] = i;
    j["kind"] = toString(v.kind);
    j["position"] = {v.position.x(), v.position.y(), v.position.z()};
    j["clearance"] = v.clearance;
    out += (i == 0 ? "\n  " : ",\n  ") + dumpCompact(j);
  }
  out += graph.vertices.empty() ? "],\n \"edges\": [" : "\n ],\n \"edges\": [";
  const std::size_t n = graph.vertices.size();
  for (std::size_t i = 0; i < graph.edges.size(); ++i) {
    const Edge& e = graph.edges[i];
    if (e.source >= n || e.target >= n || e.source == e.target) {
      failAt("cannot write graph: edge", i,
             "{" + std::to_string(e.source) + ", " + std::to_string(e.target) +
                 "} is a self loop or names no vertex");
    }
    if (!std::isfinite(e.length)) failAt("cannot write graph: edge", i, "length is not finite");
    Json j = Json::object();
    j["source"] = std::min(e.source, e.target);
    j["target"] = std::max(e.source, e.target);
    j["length"] = e.length;
    out += (i == 0 ? "\n  " : ",\n  ") + dumpCompact(j);
  }
  out += graph.edges.empty() ? "],\n \"meta\": " : "\n ],\n \"meta\": ";
  appendReadable(out, metaJson(graph, include_timings), 1);
  out += "\n}\n";
  return out;
}

std::string graphMetaToJson(const SkeletonGraph& graph, bool include_timings) {
  return dumpCompact(metaJson(graph, include_timings));
}

SkeletonGraph graphFromJson(const std::string& text) {
  Json root;
  try {
    root = Json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for 1e400
    // Drop nlohmann's "[json.exception.parse_error.101] " id; keep line and column.
    std::string message = e.what();
    if (const std::size_t end = message.find("] ");
        !message.empty() && message[0] == '[' && end != std::string::npos) {
      message.erase(0, end + 2);
    }
    fail("invalid JSON: " + message);
  }
  checkHeader(root);
  SkeletonGraph graph;
  graph.vertices = readVertices(root);
  graph.edges = readEdges(root, graph.vertices);
  graph.meta = readMeta(root, graph);
  return graph;
}

void saveGraph(const SkeletonGraph& graph, const std::string& path, bool include_timings) {
  std::string text;
  try {
    text = graphToJson(graph, include_timings);
  } catch (const std::runtime_error& e) {
    fail(path + ": " + e.what());
  }
  writeFileAtomically(path, text);
}

SkeletonGraph loadGraph(const std::string& path) {
  // A directory opens like a file and reads as empty: say what it is.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(path + ": is a directory, not a graph file");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path + ": cannot open graph file: " + errnoText());
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) fail(path + ": cannot read graph file: " + errnoText());
  if (text.tellp() <= 0) fail(path + ": empty file (0 bytes), not a graph");
  try {
    return graphFromJson(text.str());
  } catch (const std::runtime_error& e) {
    fail(path + ": " + e.what());
  }
}

}  // namespace skelgraph
