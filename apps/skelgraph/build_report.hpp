#pragma once
// What build and demo print and write about a finished build.

#include "view_inputs.hpp"

#include "skelgraph/graph.hpp"
#include "skelgraph/skeleton.hpp"

#include <functional>
#include <string>

namespace skelgraph::cli {

/// A progress line on stderr (only when stderr is a terminal and not --quiet).
std::function<void(const BuildProgress&)> progressPrinter();

/// {"counts": {...}, "timings_s": {...}} as JSON text.
std::string statsJson(const SkeletonGraph& graph);

/// A short human summary on stderr.
void printSummary(const SkeletonGraph& graph, const std::string& output);

/// view::rebuildPolyhedra, saying that it runs, how long it took and how many nodes
/// matched (and warning when not all did): what view --polyhedra and export print.
view::RebuiltPolyhedra rebuildPolyhedraReported(const SkeletonGraph& graph,
                                                const PointCloud& cloud);

}  // namespace skelgraph::cli
