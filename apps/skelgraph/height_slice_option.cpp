#include "height_slice_option.hpp"

#include "cli_common.hpp"

#include <stdexcept>
#include <vector>

namespace skelgraph::cli {

void HeightSliceOption::addTo(CLI::App& cmd, const std::string& what) {
  cmd.add_option("--slice", text,
                 "heights " + what +
                     ": auto (under the ceiling the map set-up detects, so that its points "
                     "do not hide the graph; everything where there is none), all, or LO,HI "
                     "in m")
      ->capture_default_str();
}

std::optional<view::HeightSlice> HeightSliceOption::resolve(const PreparedMap& map,
                                                            const SkeletonGraph& graph) const {
  if (text == "auto") return view::defaultHeightSlice(map.layers, graph);
  if (text == "all") return std::nullopt;
  std::vector<double> band;
  try {
    band = parseNumbers(text, 2, "--slice");
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument("--slice: expected auto, all or LO,HI (m), got '" + text + "'");
  }
  if (!(band[0] < band[1])) {
    throw std::invalid_argument("--slice: LO must be below HI, got '" + text + "'");
  }
  return view::HeightSlice{band[0], band[1]};
}

}  // namespace skelgraph::cli
