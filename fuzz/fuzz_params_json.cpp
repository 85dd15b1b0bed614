// libFuzzer target: parameter files in JSON (nlohmann).
#include "fuzz_params_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static skelgraph::fuzz::InputFile file(".json");
  skelgraph::fuzz::loadParamsOnce(file, data, size);
  return 0;
}
