// Parameter files: a flat JSON or YAML map of name: value. Both formats are reduced to
// (key, text) pairs and applied through setParam, so files, --set and presets share one
// parser and one set of messages.

#include "skelgraph/params_file.hpp"

#include "skelgraph/file_util.hpp"

#include "params/param_fields.hpp"

#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace skelgraph {
namespace {

struct Entry {
  std::string key;
  std::string value;  ///< as text, as setParam takes it
};

[[noreturn]] void fail(const std::string& path, const std::string& message) {
  throw std::runtime_error(path + ": " + message);
}

std::string readWholeFile(const std::string& path) {
  // A directory opens like a file and reads as empty, which would set nothing silently.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(path, "is a directory, not a parameter file");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, std::string("cannot open parameter file: ") + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) fail(path, std::string("cannot read parameter file: ") + std::strerror(errno));
  return text.str();
}

// nlohmann prefixes its messages with "[json.exception.parse_error.101] "; the rest (with
// line and column) is what a user needs.
std::string withoutExceptionId(const std::string& message) {
  if (!message.empty() && message.front() == '[') {
    const std::size_t end = message.find("] ");
    if (end != std::string::npos) return message.substr(end + 2);
  }
  return message;
}

std::vector<Entry> jsonEntries(const std::string& path, const std::string& text) {
  nlohmann::ordered_json root;
  try {
    root = nlohmann::ordered_json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for 1e400
    fail(path, "invalid JSON: " + withoutExceptionId(e.what()));
  }
  if (!root.is_object()) fail(path, "expected a JSON object of name: value pairs");
  std::vector<Entry> entries;
  for (const auto& [key, value] : root.items()) {
    if (value.is_string()) {
      entries.push_back({key, value.get<std::string>()});
    } else if (value.is_boolean() || value.is_number()) {
      entries.push_back({key, value.dump()});
    } else {
      fail(path, "key '" + key + "': expected a number, bool or string, not " +
                     (value.is_null() ? std::string("null")
                                      : "a nested " + std::string(value.type_name())));
    }
  }
  return entries;
}

std::vector<Entry> yamlEntries(const std::string& path, const std::string& text) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail(path, std::string("invalid YAML: ") + e.what());
  }
  std::vector<Entry> entries;
  if (root.IsNull()) return entries;  // an empty file sets nothing
  if (!root.IsMap()) fail(path, "expected a YAML map of name: value pairs");
  for (const auto& item : root) {
    if (!item.first.IsScalar()) fail(path, "parameter names must be plain scalars");
    const std::string key = item.first.Scalar();
    const YAML::Node& value = item.second;
    if (!value.IsScalar()) {
      const int line = value.Mark().line + 1;
      fail(path, "key '" + key + "' (line " + std::to_string(line) +
                     "): expected a number, bool or string, not " +
                     (value.IsNull() ? "an empty value" : "a nested sequence or map"));
    }
    entries.push_back({key, value.Scalar()});
  }
  return entries;
}

}  // namespace

void loadParamsFile(SkeletonParams& params, const std::string& path) {
  const std::string ext = lowercaseExtension(path);
  if (ext != ".json" && ext != ".yaml" && ext != ".yml") {
    fail(path, "unsupported parameter file type '" + ext + "' (use .json, .yaml or .yml)");
  }
  const std::string text = readWholeFile(path);
  const std::vector<Entry> entries =
      ext == ".json" ? jsonEntries(path, text) : yamlEntries(path, text);

  // Work on a copy so a bad file leaves the caller's params untouched.
  SkeletonParams result = params;
  // The preset replaces everything, so it must come before the keys that refine it,
  // wherever it stands in the file.
  const auto preset_entry = std::find_if(entries.begin(), entries.end(),
                                         [](const Entry& e) { return e.key == "preset"; });
  if (preset_entry != entries.end()) {
    try {
      result = preset(preset_entry->value);
    } catch (const std::invalid_argument& e) {
      fail(path, std::string("key 'preset': ") + e.what());
    }
  }
  for (const Entry& entry : entries) {
    if (entry.key == "preset") continue;
    try {
      setParam(result, entry.key, entry.value);
    } catch (const std::invalid_argument& e) {
      fail(path, e.what());
    }
    // Each key's own range is checked here, so that the message names the file; the checks
    // between parameters wait for validate(), as a later --set may still change the other.
    const detail::ParamField* field = detail::findParamField(entry.key);
    const double value = std::visit(
        [&](auto pointer) { return static_cast<double>(result.*pointer); }, field->member);
    if (!detail::inRange(field->info, value)) {
      fail(path, "parameter '" + entry.key + "' = " + detail::formatNumber(value) +
                     " is out of range: allowed " + formatRange(field->info));
    }
  }
  params = result;
}

}  // namespace skelgraph
