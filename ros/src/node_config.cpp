#include "node_config.hpp"

#include "skelgraph/memory_limit.hpp"
#include "skelgraph/params_file.hpp"

#include <ros/param.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace skelgraph::ros_node {

namespace {

// The node's own parameters; every name of paramTable() is read as well.
const std::vector<std::string>& nodeParameterNames() {
  static const std::vector<std::string> names = {
      "map_file",  "map_topic", "config",          "frame_id",         "preset",           "bounds",
      "start",     "threads",   "memory_limit_mb", "clearance_weight", "shortcut",         "margin",
      "save_path", "online",    "online_engine",   "online_tile_size", "online_voxel_size"};
  return names;
}

std::invalid_argument paramError(const std::string& name, const std::string& problem) {
  return std::invalid_argument("~" + name + ": " + problem);
}

// The parameter into `value` if it is set; one of another type is refused (nh.param would
// quietly keep the default: a margin given as text none). roscpp reads an integer as a
// double too, but rounds a double to an integer: integers are read below.
template <class T>
void readTyped(const ros::NodeHandle& nh, const std::string& name, T& value, const char* expected) {
  if (nh.hasParam(name) && !nh.getParam(name, value)) {
    throw paramError(name, std::string("expected ") + expected);
  }
}

template <>
void readTyped(const ros::NodeHandle& nh, const std::string& name, int& value,
               const char* expected) {
  XmlRpc::XmlRpcValue raw;
  if (!nh.getParam(name, raw)) return;
  if (raw.getType() != XmlRpc::XmlRpcValue::TypeInt) {
    throw paramError(name, std::string("expected ") + expected);
  }
  value = static_cast<int>(raw);
}

double toDouble(XmlRpc::XmlRpcValue& value, const std::string& name) {
  switch (value.getType()) {
    case XmlRpc::XmlRpcValue::TypeDouble:
      return static_cast<double>(value);
    case XmlRpc::XmlRpcValue::TypeInt:
      return static_cast<int>(value);
    default:
      throw paramError(name, "expected a number");
  }
}

// Numbers from a list (rosparam's [1, 2, 3]) or from text: "1,2,3" as the CLI takes them, or
// "[1,2,3]", as roscpp passes rosrun's `_start:=[1,2,3]` on (its `_name:=value` knows
// numbers and booleans, no lists).
std::vector<double> readNumbers(const ros::NodeHandle& nh, const std::string& name,
                                std::size_t count) {
  XmlRpc::XmlRpcValue value;
  nh.getParam(name, value);
  std::vector<double> numbers;
  if (value.getType() == XmlRpc::XmlRpcValue::TypeArray) {
    for (int i = 0; i < value.size(); ++i) numbers.push_back(toDouble(value[i], name));
  } else if (value.getType() == XmlRpc::XmlRpcValue::TypeString) {
    std::string text = static_cast<std::string>(value);
    for (char& c : text) {
      if (c == ',' || c == '[' || c == ']') c = ' ';
    }
    std::istringstream in(text);
    for (double v = 0; in >> v;) numbers.push_back(v);
    if (!in.eof()) throw paramError(name, "expected numbers, got '" + std::string(value) + "'");
  } else {
    throw paramError(name, "expected " + std::to_string(count) + " numbers");
  }
  if (numbers.size() != count) {
    throw paramError(name, "expected " + std::to_string(count) + " numbers, got " +
                               std::to_string(numbers.size()));
  }
  for (const double v : numbers) {
    if (!std::isfinite(v)) throw paramError(name, "numbers must be finite");
  }
  return numbers;
}

// A parameter server value as the text setParam() parses, so that the library checks types
// and names exactly as for the CLI's --set.
std::string parameterText(XmlRpc::XmlRpcValue& value, const std::string& name) {
  switch (value.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return static_cast<bool>(value) ? "true" : "false";
    case XmlRpc::XmlRpcValue::TypeInt:
      return std::to_string(static_cast<int>(value));
    case XmlRpc::XmlRpcValue::TypeDouble: {
      char buffer[32];
      const auto result = std::to_chars(buffer, buffer + sizeof buffer, static_cast<double>(value));
      return std::string(buffer, result.ptr);
    }
    case XmlRpc::XmlRpcValue::TypeString:
      return static_cast<std::string>(value);
    default:
      throw paramError(name, "expected a number or a boolean");
  }
}

// In the CLI's order: the preset, a parameter file (--config), single parameters (--set).
SkeletonParams readSkeletonParams(const ros::NodeHandle& nh, const std::string& preset_name) {
  SkeletonParams params;
  try {
    if (!preset_name.empty()) params = preset(preset_name);
  } catch (const std::invalid_argument& e) {
    throw paramError("preset", e.what());
  }
  std::string config_file;
  readTyped(nh, "config", config_file, "a path");
  if (!config_file.empty()) {
    try {
      loadParamsFile(params, config_file);
    } catch (const std::exception& e) {
      throw paramError("config", e.what());
    }
  }
  for (const ParamInfo& info : paramTable()) {
    XmlRpc::XmlRpcValue value;
    if (!nh.getParam(info.name, value)) continue;
    try {
      setParam(params, info.name, parameterText(value, info.name));
    } catch (const std::invalid_argument& e) {
      throw paramError(info.name, e.what());
    }
  }
  params.validate();
  return params;
}

}  // namespace

NodeConfig readNodeConfig(const ros::NodeHandle& nh) {
  NodeConfig config;
  readTyped(nh, "map_file", config.map_file, "a path");
  readTyped(nh, "map_topic", config.map_topic, "a topic name");
  readTyped(nh, "frame_id", config.frame_id, "a frame name");
  readTyped(nh, "preset", config.preset, "a preset's name");
  config.settings.params = readSkeletonParams(nh, config.preset);

  if (nh.hasParam("bounds")) {
    const std::vector<double> b = readNumbers(nh, "bounds", 6);
    Aabb bounds{{b[0], b[1], b[2]}, {b[3], b[4], b[5]}};
    if (!bounds.isValid()) throw paramError("bounds", "each minimum must be below its maximum");
    config.settings.bounds = bounds;
  }
  if (nh.hasParam("start")) {
    const std::vector<double> s = readNumbers(nh, "start", 3);
    config.settings.start = Vec3(s[0], s[1], s[2]);
  }
  int threads = 1;
  readTyped(nh, "threads", threads, "an integer");
  // The upper limit is the build's to check (skeleton.hpp, kMaxBuildThreads).
  if (threads < 1) throw paramError("threads", "must be 1 or more");
  config.settings.threads = threads;
  double memory_limit_mb = double(kDefaultMemoryLimitBytes >> 20);
  readTyped(nh, "memory_limit_mb", memory_limit_mb, "a number");
  if (!(memory_limit_mb > 0)) throw paramError("memory_limit_mb", "must be positive");
  config.settings.memory_limit_bytes = megabytesToBytes(memory_limit_mb);

  readTyped(nh, "clearance_weight", config.settings.clearance_weight, "a number");
  if (!(config.settings.clearance_weight >= 0)) {
    throw paramError("clearance_weight", "must be 0 or more");
  }
  readTyped(nh, "shortcut", config.settings.shortcut, "true or false");
  if (nh.hasParam("margin")) {
    double margin = 0;
    readTyped(nh, "margin", margin, "a number");
    if (!(margin >= 0)) throw paramError("margin", "must be 0 or more");
    config.settings.margin = margin;
  }
  readTyped(nh, "online", config.online, "true or false");
  std::string engine = "local";
  readTyped(nh, "online_engine", engine, "an engine's name");
  try {
    checkOnlineEngine(engine);
  } catch (const std::invalid_argument& e) {
    throw paramError("online_engine", e.what());
  }
  config.online_settings.engine = engine;
  readTyped(nh, "online_tile_size", config.online_settings.tile_size, "a number");
  if (!(config.online_settings.tile_size >= 0)) {
    throw paramError("online_tile_size", "must be 0 (chosen) or more");
  }
  readTyped(nh, "online_voxel_size", config.online_settings.voxel_size, "a number");
  if (!(config.online_settings.voxel_size >= 0)) {
    throw paramError("online_voxel_size", "must be 0 or more");
  }
  if (config.online && !config.settings.bounds) {
    throw paramError("bounds", "~online needs the area the map will cover");
  }
  return config;
}

std::vector<std::pair<std::string, std::string>> unknownParameters(const ros::NodeHandle& nh) {
  std::vector<std::string> known = nodeParameterNames();
  for (const ParamInfo& info : paramTable()) known.push_back(info.name);
  std::vector<std::string> all;
  ros::param::getParamNames(all);
  const std::string prefix = nh.getNamespace() + "/";
  std::vector<std::pair<std::string, std::string>> unknown;
  for (const std::string& full : all) {
    if (full.rfind(prefix, 0) != 0) continue;
    const std::string name = full.substr(prefix.size());
    if (std::find(known.begin(), known.end(), name) != known.end()) continue;
    unknown.emplace_back(name, nearestName(name, known));
  }
  return unknown;
}

}  // namespace skelgraph::ros_node
