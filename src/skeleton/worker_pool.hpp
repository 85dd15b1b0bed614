#pragma once
// A fixed set of worker threads for data-parallel loops whose iterations write only their
// own results (the rays of one node, say). Which thread computes an item never changes what
// is computed, so the graph is the same for every thread count.
//
// The jobs are short (a node's 100 rays take about 100 us) and come one after another, so
// waking sleeping threads through a condition variable for each (tens of microseconds)
// would cost more than it saves. Workers spin for a while after each job, checking an
// atomic job counter, and only then sleep; items are handed out in small chunks through an
// atomic counter, so a thread that got cheap rays takes more. A job does not wait for a
// worker that had not joined it by the time all items were handed out (a sleeping worker
// can take longer to wake than the whole job).

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <future>
#include <mutex>
#include <thread>
#include <vector>

namespace skelgraph::detail {

class WorkerPool {
 public:
  /// `threads` in total, the calling thread included; 1 (or less) means no workers.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int size() const { return int(workers_.size()) + 1; }

  /// Calls fn(begin, end, slot) on disjoint chunks of at most `grain` items covering [0, n)
  /// (slot: the thread, 0 for the caller, so per-thread scratch can be indexed by it) and
  /// returns when all are done. With fewer than 2 * grain items the caller does them alone.
  /// fn must not throw.
  void run(std::size_t n, const std::function<void(std::size_t, std::size_t, int)>& fn,
           std::size_t grain = 1);

  /// Hands `task` to one worker, which runs it instead of joining jobs until it is done,
  /// and returns its future (an exception it throws comes out of get()). For work that
  /// needs nothing the caller does meanwhile (the occupancy grid, during growth). Without
  /// workers the caller runs it at once. One task at a time: call again only after get().
  std::future<void> runAside(std::function<void()> task);

 private:
  void work(int slot);
  void takeChunks(int slot);
  unsigned nextGeneration() const;
  /// Makes `generation` current and wakes sleeping workers to look at it.
  void publish(unsigned generation);

  std::vector<std::thread> workers_;
  // The current job; written by run() before the generation is published.
  const std::function<void(std::size_t, std::size_t, int)>* job_ = nullptr;
  std::size_t n_ = 0;
  std::size_t grain_ = 1;
  std::atomic<std::size_t> next_{0};  ///< first item not yet handed out
  std::atomic<int> inside_{0};        ///< workers inside the current job
  std::atomic<unsigned> generation_{0};
  std::atomic<unsigned> open_{0};  ///< the generation workers may still join; 0: none
  std::atomic<int> sleeping_{0};
  std::atomic<bool> stop_{false};
  std::atomic<bool> aside_pending_{false};  ///< a task waits for a worker to take it
  std::function<void()> aside_task_;
  std::promise<void> aside_done_;
  std::mutex mutex_;
  std::condition_variable wake_;
};

}  // namespace skelgraph::detail
