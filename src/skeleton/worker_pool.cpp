#include "skeleton/worker_pool.hpp"

#include <algorithm>
#include <chrono>

namespace skelgraph::detail {

namespace {

// How long an idle worker spins before it sleeps: longer than the gap between two nodes'
// rays (building a node's shape, ~100 us), short enough not to burn a core between builds.
constexpr auto kSpinTime = std::chrono::microseconds(1000);

void relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#else
  std::this_thread::yield();
#endif
}

}  // namespace

WorkerPool::WorkerPool(int threads) {
  for (int slot = 1; slot < threads; ++slot) workers_.emplace_back([this, slot] { work(slot); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_.store(true);
  }
  wake_.notify_all();
  for (auto& w : workers_) w.join();
}

void WorkerPool::takeChunks(int slot) {
  for (;;) {
    const std::size_t begin = next_.fetch_add(grain_, std::memory_order_relaxed);
    if (begin >= n_) return;
    (*job_)(begin, std::min(n_, begin + grain_), slot);
  }
}

void WorkerPool::run(std::size_t n, const std::function<void(std::size_t, std::size_t, int)>& fn,
                     std::size_t grain) {
  grain = std::max<std::size_t>(1, grain);
  if (workers_.empty() || n < 2 * grain) {
    if (n > 0) fn(0, n, 0);
    return;
  }
  job_ = &fn;
  n_ = n;
  grain_ = grain;
  next_.store(0, std::memory_order_relaxed);
  const unsigned generation = nextGeneration();
  open_.store(generation);
  publish(generation);
  takeChunks(0);
  // Every item is handed out: close the job, then wait for the workers inside it to finish
  // their last chunk. A worker joins by entering and then checking that the job is open;
  // both sides use sequentially consistent operations, so either it sees the job closed, or
  // this thread sees it inside.
  open_.store(0);
  while (inside_.load() != 0) relax();
  job_ = nullptr;
}

unsigned WorkerPool::nextGeneration() const {
  // Generation 0 means "no job open", so it is skipped when the counter wraps.
  const unsigned generation = generation_.load() + 1;
  return generation == 0 ? 1 : generation;
}

void WorkerPool::publish(unsigned generation) {
  generation_.store(generation);  // seq_cst: before the sleeping_ check
  if (sleeping_.load() > 0) {
    std::lock_guard<std::mutex> lock(mutex_);
    wake_.notify_all();
  }
}

namespace {

void runInto(const std::function<void()>& task, std::promise<void>& done) {
  try {
    task();
    done.set_value();
  } catch (...) {
    done.set_exception(std::current_exception());
  }
}

}  // namespace

std::future<void> WorkerPool::runAside(std::function<void()> task) {
  std::promise<void> done;
  std::future<void> result = done.get_future();
  if (workers_.empty()) {
    runInto(task, done);
    return result;
  }
  aside_task_ = std::move(task);
  aside_done_ = std::move(done);
  aside_pending_.store(true);
  publish(nextGeneration());  // with no job open: wakes a worker, which finds the task
  return result;
}

void WorkerPool::work(int slot) {
  unsigned seen = 0;
  for (;;) {
    const auto spin_until = std::chrono::steady_clock::now() + kSpinTime;
    unsigned now = generation_.load(std::memory_order_acquire);
    for (int k = 0; now == seen && !stop_.load(std::memory_order_relaxed); ++k) {
      relax();
      // Now and then give the core away: with more threads than cores, spinning workers
      // would otherwise starve the thread that is producing their next job.
      if (k % 256 == 255) std::this_thread::yield();
      if (k % 256 == 255 && std::chrono::steady_clock::now() > spin_until) {
        std::unique_lock<std::mutex> lock(mutex_);
        sleeping_.fetch_add(1);
        wake_.wait(lock, [&] { return stop_.load() || generation_.load() != seen; });
        sleeping_.fetch_sub(1);
      }
      now = generation_.load(std::memory_order_acquire);
    }
    if (stop_.load()) return;
    seen = now;
    if (aside_pending_.exchange(false)) {
      // Taken by this worker alone; jobs meanwhile run without it.
      const std::function<void()> task = std::move(aside_task_);
      std::promise<void> done = std::move(aside_done_);
      runInto(task, done);
      continue;
    }
    inside_.fetch_add(1);
    if (open_.load() == now) takeChunks(slot);
    inside_.fetch_sub(1);
  }
}

}  // namespace skelgraph::detail
