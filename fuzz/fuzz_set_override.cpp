// libFuzzer target: `--set key=value`, one override per input line (as repeated --set
// options apply in order), then validate().
#include "skelgraph/params.hpp"

#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream lines(std::string(reinterpret_cast<const char*>(data), size));
  skelgraph::SkeletonParams params;
  try {
    for (std::string line; std::getline(lines, line);) skelgraph::applyOverride(params, line);
    params.validate();
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
