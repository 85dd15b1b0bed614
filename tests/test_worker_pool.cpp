// The worker pool: data-parallel jobs cover every item once, and a task handed aside runs on
// a worker while jobs go on, with its exceptions passed to the caller.

#include "skeleton/worker_pool.hpp"
#include "skelgraph/kdtree_map.hpp"
#include "skelgraph/memory_limit.hpp"
#include "skelgraph/scenes.hpp"
#include "skelgraph/skeleton.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

namespace skelgraph::detail {
namespace {

TEST(WorkerPool, AJobCoversEveryItemOnce) {
  for (int threads : {1, 2, 4}) {
    WorkerPool pool(threads);
    std::vector<std::atomic<int>> hits(1000);
    pool.run(
        hits.size(),
        [&](std::size_t begin, std::size_t end, int) {
          for (std::size_t i = begin; i < end; ++i) hits[i].fetch_add(1);
        },
        7);
    for (std::size_t i = 0; i < hits.size(); ++i) ASSERT_EQ(hits[i].load(), 1) << i;
  }
}

TEST(WorkerPool, ATaskAsideRunsOnAWorkerWhileJobsGoOn) {
  WorkerPool pool(2);
  std::atomic<bool> release{false};
  std::thread::id ran_on;
  auto done = pool.runAside([&] {
    ran_on = std::this_thread::get_id();
    // Waits for the caller (with a deadline, so a pool that ran the task in the caller
    // fails the test instead of hanging it).
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (!release.load() && std::chrono::steady_clock::now() < deadline)
      std::this_thread::yield();
  });
  // The worker is busy aside, so the caller does the job alone, and it still completes.
  std::atomic<int> items{0};
  pool.run(
      100, [&](std::size_t begin, std::size_t end, int) { items += int(end - begin); }, 4);
  EXPECT_EQ(items.load(), 100);
  EXPECT_EQ(done.wait_for(std::chrono::seconds(0)), std::future_status::timeout);
  release.store(true);
  done.get();
  EXPECT_NE(ran_on, std::this_thread::get_id());
  // Afterwards the worker joins jobs again (a second task aside also runs).
  bool second = false;
  pool.runAside([&] { second = true; }).get();
  EXPECT_TRUE(second);
}

TEST(WorkerPool, ATaskAsidePassesItsExceptionToTheCaller) {
  for (int threads : {1, 2}) {
    WorkerPool pool(threads);
    auto done = pool.runAside([] { throw std::runtime_error("aside failed"); });
    EXPECT_THROW(done.get(), std::runtime_error) << threads << " threads";
  }
}

TEST(WorkerPool, WithoutWorkersATaskAsideRunsAtOnceInTheCaller) {
  WorkerPool pool(1);
  std::thread::id ran_on;
  auto done = pool.runAside([&] { ran_on = std::this_thread::get_id(); });
  EXPECT_EQ(done.wait_for(std::chrono::seconds(0)), std::future_status::ready);
  EXPECT_EQ(ran_on, std::this_thread::get_id());
}

// The build's occupancy grid is built aside with more than one thread: a grid over the
// memory limit is still refused, with the same error as with one thread.
TEST(WorkerPool, TheGridBuiltAsideStillHonoursTheMemoryLimit) {
  const Scene scene = generateScene("office");
  const KdTreeMap map(scene.cloud);
  for (int threads : {1, 2}) {
    BuildOptions options;
    options.threads = threads;
    options.memory_limit_bytes = 1 << 20;
    EXPECT_THROW(buildSkeleton(map, scene.bounds, scene.start, preset(scene.preset), options),
                 MemoryLimitError)
        << threads << " threads";
  }
}

}  // namespace
}  // namespace skelgraph::detail
