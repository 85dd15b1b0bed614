#include "build_queue.hpp"

#include <utility>

namespace skelgraph::ros_node {

BuildQueue::BuildQueue(std::function<void(MapRequest)> build)
    : build_(std::move(build)), worker_([this] { run(); }) {}

BuildQueue::~BuildQueue() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    waiting_.reset();
  }
  wake_.notify_all();
  worker_.join();
}

bool BuildQueue::submit(MapRequest request) {
  bool replaced = false;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    replaced = waiting_.has_value();
    waiting_ = std::move(request);
  }
  wake_.notify_one();
  return replaced;
}

void BuildQueue::run() {
  for (;;) {
    MapRequest request;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || waiting_.has_value(); });
      if (stopping_) return;
      request = std::move(*waiting_);
      waiting_.reset();
    }
    build_(std::move(request));
  }
}

}  // namespace skelgraph::ros_node
