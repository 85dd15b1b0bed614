// libFuzzer target: loadMap on .obj files (OBJ triangle meshes).
#include "fuzz_point_cloud.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static skelgraph::fuzz::InputFile file(".obj");
  skelgraph::fuzz::loadMapOnce(file, data, size);
  return 0;
}
