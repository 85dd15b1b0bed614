#include "graph_outputs.hpp"

#include <filesystem>
#include <stdexcept>

namespace skelgraph::cli {

namespace fs = std::filesystem;

namespace {

// The same file, also through links or different spellings ("./m.pcd", "dir/../m.pcd").
bool sameFile(const std::string& a, const std::string& b) {
  std::error_code ec_a, ec_b;
  if (fs::equivalent(a, b, ec_a)) return true;
  const fs::path pa = fs::weakly_canonical(a, ec_a), pb = fs::weakly_canonical(b, ec_b);
  return !ec_a && !ec_b && pa == pb;
}

}  // namespace

void GraphOutputOptions::addTo(CLI::App& cmd, bool polyhedra_rebuilt) {
  cmd.add_option("--format", format,
                 "graph file format: json, graphml, ply or obj (default: from the -o extension)");
  cmd.add_option("--polyhedra", polyhedra,
                 std::string("also write every node's star-shaped polyhedron as one mesh "
                             "(.ply: face property node; .obj: group node_<id>)") +
                     (polyhedra_rebuilt ? "; rebuilds the skeleton from --map with the "
                                          "graph's recorded parameters, bounds and start"
                                        : ""));
  cmd.add_option("--corridors", corridors,
                 "also write a convex polytope A x <= b around each node that holds no map "
                 "point (JSON, see README)");
  cmd.add_option("--corridor-radius", corridor_radius,
                 "m, corridors reach at most this far from their node (default: the graph's "
                 "max_ray_length)")
      ->check(CLI::PositiveNumber);
}

GraphFormat outputGraphFormat(const std::string& path, const std::string& format) {
  try {
    return chooseGraphFormat(path, format);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument((format.empty() ? "-o " : "--format: ") + std::string(e.what()) +
                                (format.empty() ? "; or give --format" : ""));
  }
}

void checkDistinctFiles(const NamedPaths& inputs, const NamedPaths& outputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const auto& [option, path] = outputs[i];
    if (path.empty()) continue;
    for (const auto& [input_option, input] : inputs) {
      if (!input.empty() && sameFile(path, input)) {
        throw std::invalid_argument(option + " " + path + " is the " + input_option +
                                    " file; it would be overwritten");
      }
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (!outputs[j].second.empty() && sameFile(path, outputs[j].second)) {
        throw std::invalid_argument(option + " " + path + " is also given to " + outputs[j].first +
                                    "; give another file name");
      }
    }
  }
}

void writeAllOrNone(const std::vector<PendingOutput>& outputs) {
  std::size_t written = 0;
  try {
    for (const PendingOutput& out : outputs) {
      out.write(out.path);
      ++written;
    }
  } catch (...) {
    for (std::size_t i = 0; i < written; ++i) {
      std::error_code ignored;
      fs::remove(outputs[i].path, ignored);
    }
    throw;
  }
}

}  // namespace skelgraph::cli
