#pragma once
// Parameter files (JSON, YAML): part of skelgraph::formats, which links nlohmann_json and
// yaml-cpp, so that the core library needs neither.

#include "skelgraph/params.hpp"

#include <string>

namespace skelgraph {

/// Applies every key of a JSON or YAML file (chosen by extension; .json, .yaml, .yml) onto
/// params. A key "preset" is applied first. Throws std::runtime_error with file and key.
void loadParamsFile(SkeletonParams& params, const std::string& path);

}  // namespace skelgraph
