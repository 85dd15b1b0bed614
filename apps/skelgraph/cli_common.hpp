#pragma once
// Pieces shared by the subcommands: parsing of vectors, parameter assembly, map loading,
// messages. Only the CLI talks to people; the library returns values and throws.

#include "skelgraph/params.hpp"
#include "skelgraph/types.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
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

/// CLI11 range checks with short messages ("must be > 0, got -1"; CLI11's own print the
/// range up to the largest double in full).
CLI::Validator positiveNumber();
CLI::Validator nonNegativeNumber();

/// One line for a CLI11 parse error: its message, the nearest valid option for an unknown
/// one, and where the help is.
std::string parseErrorMessage(const CLI::App& app, const CLI::ParseError& error);

/// --memory-limit MB on a command; memoryLimitBytes() converts the value to bytes.
void addMemoryLimitOption(CLI::App& cmd, std::size_t& megabytes);
std::size_t memoryLimitBytes(std::size_t megabytes);

/// Seconds since `t0`.
double secondsSince(std::chrono::steady_clock::time_point t0);

std::string formatVec3(const Vec3& p, int precision = 2);

}  // namespace skelgraph::cli
