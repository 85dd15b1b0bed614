#include "build_queue.hpp"

#include <utility>

namespace skelgraph::ros_node {

BuildQueue::BuildQueue(std::function<void(MapRequest)> build, bool increments)
    : build_(std::move(build)), increments_(increments), worker_([this] { run(); }) {}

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
    if (replaced && increments_ && waiting_->file.empty() && request.file.empty()) {
      auto& points = waiting_->cloud.points;
      points.insert(points.end(), request.cloud.points.begin(), request.cloud.points.end());
      waiting_->skipped_points += request.skipped_points;
      waiting_->frame_id = request.frame_id;
    } else {
      waiting_ = std::move(request);
    }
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
