// The same input and parameters give a byte-identical graph: run after run, and whatever the
// number of threads.

#include "skelgraph/graph_io.hpp"
#include "skelgraph/pipeline.hpp"
#include "skelgraph/scenes.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace skelgraph {
namespace {

std::string buildJson(const Scene& scene, int threads) {
  PipelineOptions options;
  options.bounds = scene.bounds;
  options.build.threads = threads;
  return graphToJson(buildFromCloud(scene.cloud, preset(scene.preset), options).graph, false);
}

TEST(Determinism, SameGraphForEveryThreadCount) {
  for (const char* name : {"office", "multistorey", "forest"}) {
    const Scene scene = generateScene(name);
    const std::string one = buildJson(scene, 1);
    EXPECT_GT(one.size(), 1000u);
    EXPECT_EQ(buildJson(scene, 1), one) << name << ": two runs differ";
    EXPECT_EQ(buildJson(scene, 2), one) << name << ": 2 threads differ from 1";
    EXPECT_EQ(buildJson(scene, 5), one) << name << ": 5 threads differ from 1";
  }
}

TEST(Determinism, RejectsABadThreadCount) {
  const Scene scene = generateScene("office");
  PipelineOptions options;
  options.bounds = scene.bounds;
  for (int threads : {0, -1, kMaxBuildThreads + 1}) {
    options.build.threads = threads;
    EXPECT_THROW(buildFromCloud(scene.cloud, preset(scene.preset), options), std::invalid_argument);
  }
}

}  // namespace
}  // namespace skelgraph
