#pragma once
// The evaluation report as JSON: part of skelgraph::formats.

#include "skelgraph/evaluate.hpp"

#include <string>

namespace skelgraph {

/// The report as JSON text, the document `skelgraph eval --json` prints: margin_m,
/// grid_resolution_m, counts, validity, free_space, coverage, queries, timings_s.
/// Undefined fractions and medians (NaN) are null. `indent` < 0: one line.
std::string evalReportToJson(const EvalReport& report, int indent = 2);

}  // namespace skelgraph
