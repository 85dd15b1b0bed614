#pragma once
// The output files `build` and `export` share: the graph in any format, the node
// polyhedra as a mesh, the convex corridors as JSON; checked before any work, written all
// or none.

#include "skelgraph/graph_formats.hpp"

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace skelgraph::cli {

/// --format, --polyhedra, --corridors, --corridor-radius.
struct GraphOutputOptions {
  std::string format;
  std::string polyhedra;
  std::string corridors;
  double corridor_radius = 0;
  void addTo(CLI::App& cmd, bool polyhedra_rebuilt);
};

/// The format of -o PATH (from --format or the extension); std::invalid_argument saying
/// which option to fix.
GraphFormat outputGraphFormat(const std::string& path, const std::string& format);

/// (option, path) pairs; empty paths are skipped.
using NamedPaths = std::vector<std::pair<std::string, std::string>>;

/// Refuses outputs that are the same file as an input or as each other (also through
/// links or other spellings), with std::invalid_argument naming both options.
void checkDistinctFiles(const NamedPaths& inputs, const NamedPaths& outputs);

/// One file to write: its path and the call that writes it (atomically).
struct PendingOutput {
  std::string path;
  std::function<void(const std::string&)> write;
};

/// Writes each in order; if one fails, removes those already written and rethrows, so an
/// error exit leaves no output behind.
void writeAllOrNone(const std::vector<PendingOutput>& outputs);

}  // namespace skelgraph::cli
