#pragma once
// --slice of `skelgraph view` and `skelgraph render`: which heights the first picture shows.

#include "view_slice.hpp"

#include "skelgraph/map_pipeline.hpp"

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

namespace skelgraph::cli {

struct HeightSliceOption {
  std::string text = "auto";

  /// Adds --slice to `cmd`; `what` says what the band limits ("the page opens on", ...).
  void addTo(CLI::App& cmd, const std::string& what);
  /// "auto": view::defaultHeightSlice (under a detected ceiling, else everything); "all":
  /// nullopt; "LO,HI": that band in m. Throws std::invalid_argument naming --slice.
  std::optional<view::HeightSlice> resolve(const PreparedMap& map,
                                           const SkeletonGraph& graph) const;
};

}  // namespace skelgraph::cli
