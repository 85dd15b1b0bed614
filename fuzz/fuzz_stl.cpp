// libFuzzer target: loadMap on .stl files (STL triangle meshes (ascii and binary)).
#include "fuzz_point_cloud.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static skelgraph::fuzz::InputFile file(".stl");
  skelgraph::fuzz::loadMapOnce(file, data, size);
  return 0;
}
