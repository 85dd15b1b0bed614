#pragma once
// Pieces shared by the subcommands: parsing of vectors, parameter assembly, map loading,
// messages. Only the CLI talks to people; the library returns values and throws.

#include "skelgraph/graph.hpp"
#include "skelgraph/io.hpp"
#include "skelgraph/map_backend.hpp"
#include "skelgraph/map_pipeline.hpp"
#include "skelgraph/map_setup.hpp"
#include "skelgraph/params.hpp"
#include "skelgraph/types.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <exception>
#include <optional>
#include <string>
#include <vector>

namespace skelgraph::cli {

/// Verbosity shared by all commands (--quiet / --verbose on the top-level app).
enum class Verbosity { Quiet, Normal, Verbose };
Verbosity& verbosity();

/// Prints to stderr unless --quiet.
void note(const std::string& message);
/// Prints to stderr only with --verbose.
void detail(const std::string& message);

/// Parses exactly `count` comma-separated finite numbers (throws std::invalid_argument
/// naming `what`).
std::vector<double> parseNumbers(const std::string& text, std::size_t count,
                                 const std::string& what);
/// Parses "x,y,z" (throws std::invalid_argument naming `what`).
Vec3 parseVec3(const std::string& text, const std::string& what);
/// Parses "xmin,ymin,zmin,xmax,ymax,zmax" and checks min < max on every axis.
Aabb parseBounds(const std::string& text);

/// The parameter options every command that builds a skeleton takes.
struct ParamOptions {
  std::string preset;
  std::string config;
  std::vector<std::string> overrides;
  /// preset, then config file, then each --set, then validate().
  SkeletonParams resolve() const;
  void addTo(CLI::App& cmd);
};

/// The map options of every command that loads a map: how to read it (OctoMap unknown
/// space, mesh sampling at the params' resolution), what to index it with, the memory cap.
struct MapOptions {
  std::string backend = "auto";
  std::string unknown = "occupied";
  double memory_limit_mb = double(kDefaultMemoryLimitBytes >> 20);
  bool remove_outliers = false;
  /// Adds --backend (with this default; none if empty), --unknown, --memory-limit, and
  /// --remove-outliers when `outliers` is set.
  void addTo(CLI::App& cmd, const std::string& default_backend, bool outliers);
  std::size_t memoryLimitBytes() const;
  /// The library's options for reading and setting up the map.
  MapSetupOptions setup() const;
  BackendKind backendKind() const;
};

/// prepareMap() with these options (with --verbose, says what was loaded).
PreparedMap loadMapForBuild(const std::string& path, const SkeletonParams& params,
                            const MapOptions& options);
/// "loaded N points from PATH (format, ...)", the line --verbose prints about a map.
std::string loadLine(const PreparedMap& map);

/// The parameters a graph was built with (paramsFromMeta), for loading its map the same way;
/// with --verbose, says which recorded entries were left out.
SkeletonParams graphParams(const SkeletonGraph& graph);

/// Builds the distance backend over `bounds` (with --verbose, says which).
DistanceBackend makeBackend(const PreparedMap& map, const Aabb& bounds,
                            const SkeletonParams& params, const MapOptions& options);
/// "backend: grid (why; memory, seconds)", the one line build prints about it.
std::string backendLine(const DistanceBackend& backend);

/// The message of a library error as the CLI prints it: a MemoryLimitError also names the
/// option that raises the limit.
std::string errorMessage(const std::exception& error);

/// CLI11 range checks with short messages ("must be > 0, got -1"; CLI11's own print the
/// range up to the largest double in full).
CLI::Validator positiveNumber();
CLI::Validator nonNegativeNumber();

/// One line for a CLI11 parse error: its message, the nearest valid option for an unknown
/// one, and where the help is.
std::string parseErrorMessage(const CLI::App& app, const CLI::ParseError& error);

/// Seconds since `t0`.
double secondsSince(std::chrono::steady_clock::time_point t0);

std::string formatVec3(const Vec3& p, int precision = 2);

}  // namespace skelgraph::cli
