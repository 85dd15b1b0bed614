// libFuzzer target: loadPointCloud on .pcd files (ascii, binary, binary_compressed).
#include "fuzz_point_cloud.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static skelgraph::fuzz::InputFile file(".pcd");
  skelgraph::fuzz::loadPointCloudOnce(file, data, size);
  return 0;
}
