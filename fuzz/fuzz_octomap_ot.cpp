// libFuzzer target: loadMap on .ot files (OctoMap full trees).
#include "fuzz_point_cloud.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static skelgraph::fuzz::InputFile file(".ot");
  skelgraph::fuzz::loadMapOnce(file, data, size);
  return 0;
}
