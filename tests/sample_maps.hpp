#pragma once
// Where the tests find the shared sample maps (real scans, never copied into the
// repository): the folder SKELGRAPH_SAMPLE_MAPS names, else ../shared/maps beside the
// repository. A test that needs one skips, saying where it looked, when it is absent.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace skelgraph::testing {

inline std::filesystem::path sampleMapsDir() {
  const char* env = std::getenv("SKELGRAPH_SAMPLE_MAPS");
  if (env != nullptr && *env != '\0') return env;
  return SKELGRAPH_SHARED_MAPS;  // ../shared/maps from the repository root (tests/CMakeLists.txt)
}

/// The path of the sample map `file` (which may not exist).
inline std::filesystem::path sampleMap(const std::string& file) {
  return sampleMapsDir() / file;
}

/// Why a test of the sample map `file` cannot run; "" when the map is there.
inline std::string sampleMapAbsence(const std::string& file) {
  const std::filesystem::path path = sampleMap(file);
  if (std::filesystem::exists(path)) return "";
  return path.string() + " is absent (SKELGRAPH_SAMPLE_MAPS names the sample maps' folder)";
}

}  // namespace skelgraph::testing

/// Skips the running test, with the reason, unless the sample map `file` is there.
#define SKIP_WITHOUT_SAMPLE_MAP(file)                                                  \
  do {                                                                                 \
    const std::string skelgraph_absence_ = skelgraph::testing::sampleMapAbsence(file); \
    if (!skelgraph_absence_.empty()) GTEST_SKIP() << skelgraph_absence_;               \
  } while (false)
