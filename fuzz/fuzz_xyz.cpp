// libFuzzer target: loadMap on .xyz files (plain x y z text).
#include "fuzz_point_cloud.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static skelgraph::fuzz::InputFile file(".xyz");
  skelgraph::fuzz::loadMapOnce(file, data, size);
  return 0;
}
