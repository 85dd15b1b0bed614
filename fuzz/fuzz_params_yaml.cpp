// libFuzzer target: parameter files in YAML (yaml-cpp).
#include "fuzz_params_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static skelgraph::fuzz::InputFile file(".yaml");
  skelgraph::fuzz::loadParamsOnce(file, data, size);
  return 0;
}
