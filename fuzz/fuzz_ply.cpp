// libFuzzer target: loadPointCloud on .ply files (ascii and both binary byte orders).
#include "fuzz_point_cloud.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static skelgraph::fuzz::InputFile file(".ply");
  skelgraph::fuzz::loadPointCloudOnce(file, data, size);
  return 0;
}
