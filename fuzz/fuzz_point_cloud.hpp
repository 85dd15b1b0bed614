#pragma once
// One fuzz run of loadPointCloud: it must load or throw std::runtime_error, and what it
// loads must keep the loader's promises (only finite points, none beyond 1e6 m, counts that
// add up). Anything else aborts, which libFuzzer reports as a crash.

#include "fuzz_input_file.hpp"
#include "skelgraph/io.hpp"

#include <cstdlib>
#include <stdexcept>

namespace skelgraph::fuzz {

inline void loadPointCloudOnce(InputFile& file, const std::uint8_t* data, std::size_t size) {
  const std::string& path = file.write(data, size);
  try {
    LoadReport report;
    const PointCloud cloud = loadPointCloud(path, &report);
    if (cloud.empty() || cloud.size() + report.points_skipped != report.points_read) std::abort();
    for (const Vec3f& p : cloud.points) {
      if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 1e6f) std::abort();
    }
  } catch (const std::runtime_error&) {
    // A refused file: the expected outcome for most inputs.
  }
}

/// One fuzz run of loadMap (meshes, xyz text, OctoMap): load or throw std::runtime_error
/// (a memory cap is a runtime_error too), and only finite points within 1e6 m. The small
/// memory cap keeps a file that claims a huge mesh or tree from exhausting the fuzzer.
inline void loadMapOnce(InputFile& file, const std::uint8_t* data, std::size_t size) {
  const std::string& path = file.write(data, size);
  try {
    LoadOptions options;
    options.resolution = 0.05;
    options.memory_limit_bytes = std::size_t{64} << 20;
    const PointCloud cloud = loadMap(path, options);
    if (cloud.empty()) std::abort();
    for (const Vec3f& p : cloud.points) {
      if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 1e6f) std::abort();
    }
  } catch (const std::runtime_error&) {
    // A refused file: the expected outcome for most inputs.
  }
}

}  // namespace skelgraph::fuzz
