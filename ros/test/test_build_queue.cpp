// The node's build queue without ROS: what waits, in what order, while a build runs.

#include "../src/build_queue.hpp"

#include <gtest/gtest.h>

#include <condition_variable>
#include <mutex>
#include <string>
#include <vector>

namespace {

using skelgraph::Vec3f;
using skelgraph::ros_node::BuildQueue;
using skelgraph::ros_node::MapRequest;
using skelgraph::ros_node::Submitted;
using skelgraph::ros_node::Waiting;

MapRequest cloudOf(const std::string& name, int points) {
  MapRequest request;
  request.source = name;
  for (int k = 0; k < points; ++k) request.cloud.points.push_back(Vec3f(float(k), 0, 0));
  return request;
}

MapRequest fileOf(const std::string& path) {
  MapRequest request;
  request.file = path;
  request.source = path;
  return request;
}

// Records what the worker builds; the first build holds the worker until released, so that
// the requests submitted meanwhile wait.
class Recorder {
 public:
  void build(MapRequest request) {
    std::unique_lock<std::mutex> lock(mutex_);
    built_.push_back(request.source + ":" + std::to_string(request.cloud.size()));
    changed_.notify_all();
    if (built_.size() == 1) changed_.wait(lock, [this] { return released_; });
  }
  void waitForBuilds(std::size_t count) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return built_.size() >= count; });
  }
  void release() {
    const std::lock_guard<std::mutex> lock(mutex_);
    released_ = true;
    changed_.notify_all();
  }
  std::vector<std::string> built() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return built_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::string> built_;
  bool released_ = false;
};

TEST(BuildQueue, IncrementsInTurnAreBuiltOneByOneInOrder) {
  Recorder recorder;
  BuildQueue queue([&](MapRequest r) { recorder.build(std::move(r)); }, Waiting::InTurn);
  queue.submit(cloudOf("a", 1));
  recorder.waitForBuilds(1);  // a is being built
  for (const auto& [name, ahead] : {std::pair("b", 0u), std::pair("c", 1u), std::pair("d", 2u)}) {
    const Submitted done = queue.submit(cloudOf(name, 2));
    EXPECT_EQ(done.action, Submitted::Action::Queued) << name;
    EXPECT_EQ(done.ahead, ahead) << name;
  }
  recorder.release();
  recorder.waitForBuilds(4);
  EXPECT_EQ(recorder.built(), (std::vector<std::string>{"a:1", "b:2", "c:2", "d:2"}));
}

TEST(BuildQueue, MergedIncrementsWaitAsOneButNotInAMapFile) {
  Recorder recorder;
  BuildQueue queue([&](MapRequest r) { recorder.build(std::move(r)); }, Waiting::Merged);
  queue.submit(cloudOf("a", 1));
  recorder.waitForBuilds(1);
  EXPECT_EQ(queue.submit(cloudOf("b", 2)).action, Submitted::Action::Queued);
  EXPECT_EQ(queue.submit(cloudOf("c", 3)).action, Submitted::Action::Merged);
  // A map file waits in its turn; the increment after it waits behind it, whole.
  EXPECT_EQ(queue.submit(fileOf("f")).action, Submitted::Action::Queued);
  const Submitted behind = queue.submit(cloudOf("d", 4));
  EXPECT_EQ(behind.action, Submitted::Action::Queued);
  EXPECT_EQ(behind.ahead, 2u);
  recorder.release();
  recorder.waitForBuilds(4);
  EXPECT_EQ(recorder.built(), (std::vector<std::string>{"a:1", "b:5", "f:0", "d:4"}));
}

TEST(BuildQueue, WholeMapsKeepOnlyTheNewestWaiting) {
  Recorder recorder;
  BuildQueue queue([&](MapRequest r) { recorder.build(std::move(r)); });
  queue.submit(cloudOf("a", 1));
  recorder.waitForBuilds(1);
  EXPECT_EQ(queue.submit(cloudOf("b", 2)).action, Submitted::Action::Queued);
  const Submitted newer = queue.submit(cloudOf("c", 3));
  EXPECT_EQ(newer.action, Submitted::Action::Replaced);
  EXPECT_EQ(newer.ahead, 1u);
  recorder.release();
  recorder.waitForBuilds(2);
  // Nothing else comes: the queue is empty once c is built.
  queue.submit(cloudOf("e", 1));
  recorder.waitForBuilds(3);
  EXPECT_EQ(recorder.built(), (std::vector<std::string>{"a:1", "c:3", "e:1"}));
}

}  // namespace
