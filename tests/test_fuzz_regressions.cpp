// Every input the fuzzers (fuzz/) ever crashed on, kept in tests/data/fuzz_regressions/
// <target>/, fed through the same loader again: it must load or throw a clean
// std::runtime_error / std::invalid_argument (never crash, hang or, in the sanitizer build,
// touch memory it should not). The fuzzers' seeds (fuzz/corpus/<target>/) run too, and
// must load: they are the valid files the fuzzing starts from.

#include "skelgraph/graph_io.hpp"
#include "skelgraph/io.hpp"
#include "skelgraph/params.hpp"
#include "skelgraph/params_file.hpp"

#include "shell_test_utils.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using skelgraph::testing::readFile;

// The loaders dispatch on the extension, so each input is copied to a file with the one its
// target used.
std::string copyWithExtension(const fs::path& input, const std::string& extension) {
  const fs::path copy = fs::temp_directory_path() /
                        ("skelgraph_fuzz_regression_" + std::to_string(::getpid()) + extension);
  fs::copy_file(input, copy, fs::copy_options::overwrite_existing);
  return copy.string();
}

// One fuzz target's loader, as the target calls it.
const std::map<std::string, std::function<void(const fs::path&)>>& loaders() {
  static const std::map<std::string, std::function<void(const fs::path&)>> table = {
      {"pcd", [](const fs::path& p) { skelgraph::loadPointCloud(copyWithExtension(p, ".pcd")); }},
      {"ply", [](const fs::path& p) { skelgraph::loadPointCloud(copyWithExtension(p, ".ply")); }},
      {"xyz", [](const fs::path& p) { skelgraph::loadMap(copyWithExtension(p, ".xyz")); }},
      {"obj", [](const fs::path& p) { skelgraph::loadMap(copyWithExtension(p, ".obj")); }},
      {"stl", [](const fs::path& p) { skelgraph::loadMap(copyWithExtension(p, ".stl")); }},
      {"octomap_bt", [](const fs::path& p) { skelgraph::loadMap(copyWithExtension(p, ".bt")); }},
      {"octomap_ot", [](const fs::path& p) { skelgraph::loadMap(copyWithExtension(p, ".ot")); }},
      {"graph_json",
       [](const fs::path& p) {
         const std::string written = skelgraph::graphToJson(skelgraph::graphFromJson(readFile(p)));
         if (skelgraph::graphToJson(skelgraph::graphFromJson(written)) != written)
           throw std::logic_error("the graph does not read back to the text it wrote");
       }},
      {"params_yaml",
       [](const fs::path& p) {
         skelgraph::SkeletonParams params;
         skelgraph::loadParamsFile(params, copyWithExtension(p, ".yaml"));
         params.validate();
       }},
      {"params_json",
       [](const fs::path& p) {
         skelgraph::SkeletonParams params;
         skelgraph::loadParamsFile(params, copyWithExtension(p, ".json"));
         params.validate();
       }},
      {"set_override",
       [](const fs::path& p) {
         skelgraph::SkeletonParams params;
         std::istringstream lines(readFile(p));
         for (std::string line; std::getline(lines, line);) skelgraph::applyOverride(params, line);
         params.validate();
       }},
  };
  return table;
}

std::vector<fs::path> filesUnder(const fs::path& dir) {
  std::vector<fs::path> files;
  if (!fs::is_directory(dir)) return files;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file() && entry.path().filename().string()[0] != '.')
      files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

const fs::path kSource = SKELGRAPH_SOURCE_DIR;

TEST(FuzzRegressions, EveryTargetHasALoaderAndSeeds) {
  for (const auto& entry : fs::directory_iterator(kSource / "fuzz" / "corpus")) {
    const std::string target = entry.path().filename().string();
    EXPECT_EQ(loaders().count(target), 1u) << "no loader for fuzz/corpus/" << target;
  }
  for (const auto& [target, load] : loaders())
    EXPECT_FALSE(filesUnder(kSource / "fuzz" / "corpus" / target).empty()) << target;
}

TEST(FuzzRegressions, SeedsLoad) {
  for (const auto& [target, load] : loaders()) {
    for (const fs::path& seed : filesUnder(kSource / "fuzz" / "corpus" / target)) {
      EXPECT_NO_THROW(load(seed)) << target << ": " << seed;
    }
  }
}

TEST(FuzzRegressions, CrashInputsLoadOrFailCleanly) {
  std::size_t inputs = 0;
  for (const auto& [target, load] : loaders()) {
    for (const fs::path& input :
         filesUnder(kSource / "tests" / "data" / "fuzz_regressions" / target)) {
      ++inputs;
      try {
        load(input);
      } catch (const std::runtime_error& e) {
        // Refused: the message must be one line (the CLI prints it as one).
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << input;
      } catch (const std::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << input;
      }
    }
  }
  RecordProperty("inputs", int(inputs));
}

}  // namespace
