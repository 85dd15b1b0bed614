#pragma once
// A fixed set of worker threads for data-parallel loops whose iterations write only their
// own results (the rays of one node, say). Work is split into contiguous chunks by index,
// so which thread computes an item never changes what is computed: the graph is the same
// for every thread count.

#include <condition_variable>
#include <cstddef>
#include <functional>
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

  /// Calls fn(begin, end, slot) on disjoint chunks covering [0, n), one chunk per thread
  /// (slot 0 is the calling thread), and returns when all are done. Below `min_chunk` items
  /// per thread, fewer threads are used. fn must not throw.
  void run(std::size_t n, const std::function<void(std::size_t, std::size_t, int)>& fn,
           std::size_t min_chunk = 1);

 private:
  void work(int slot);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(std::size_t, std::size_t, int)>* job_ = nullptr;
  std::size_t n_ = 0;
  int active_ = 0;   ///< threads taking part in the current job
  int pending_ = 0;  ///< workers still busy with it
  unsigned generation_ = 0;
  bool stop_ = false;
};

}  // namespace skelgraph::detail
