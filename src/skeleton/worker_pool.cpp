#include "skeleton/worker_pool.hpp"

#include <algorithm>

namespace skelgraph::detail {

namespace {
std::pair<std::size_t, std::size_t> chunk(std::size_t n, int parts, int index) {
  const std::size_t begin = n * std::size_t(index) / std::size_t(parts);
  const std::size_t end = n * std::size_t(index + 1) / std::size_t(parts);
  return {begin, end};
}
}  // namespace

WorkerPool::WorkerPool(int threads) {
  for (int slot = 1; slot < threads; ++slot) workers_.emplace_back([this, slot] { work(slot); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (auto& w : workers_) w.join();
}

void WorkerPool::run(std::size_t n, const std::function<void(std::size_t, std::size_t, int)>& fn,
                     std::size_t min_chunk) {
  const auto useful = int(std::min<std::size_t>(
      std::size_t(size()), std::max<std::size_t>(1, n / std::max<std::size_t>(1, min_chunk))));
  if (useful <= 1) {
    fn(0, n, 0);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &fn;
    n_ = n;
    active_ = useful;
    pending_ = useful - 1;
    ++generation_;
  }
  wake_.notify_all();
  const auto [begin, end] = chunk(n, useful, 0);
  fn(begin, end, 0);
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return pending_ == 0; });
  job_ = nullptr;
}

void WorkerPool::work(int slot) {
  unsigned seen = 0;
  for (;;) {
    std::unique_lock<std::mutex> lock(mutex_);
    wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
    if (stop_) return;
    seen = generation_;
    if (slot >= active_) continue;  // this job needs fewer threads
    const auto* job = job_;
    const auto [begin, end] = chunk(n_, active_, slot);
    lock.unlock();
    (*job)(begin, end, slot);
    lock.lock();
    if (--pending_ == 0) done_.notify_one();
  }
}

}  // namespace skelgraph::detail
