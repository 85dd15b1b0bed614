#include "build_queue.hpp"

#include <utility>

namespace skelgraph::ros_node {

BuildQueue::BuildQueue(std::function<void(MapRequest)> build, Waiting waiting)
    : build_(std::move(build)), how_(waiting), worker_([this] { run(); }) {}

BuildQueue::~BuildQueue() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    waiting_.clear();
  }
  wake_.notify_all();
  worker_.join();
}

std::size_t BuildQueue::submit(MapRequest request) {
  std::size_t ahead = 0;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    ahead = waiting_.size();
    if (how_ == Waiting::Newest) {
      waiting_.clear();
      waiting_.push_back(std::move(request));
    } else if (how_ == Waiting::Merged && ahead > 0 && waiting_.back().file.empty() &&
               request.file.empty()) {
      MapRequest& last = waiting_.back();
      last.cloud.points.insert(last.cloud.points.end(), request.cloud.points.begin(),
                               request.cloud.points.end());
      last.skipped_points += request.skipped_points;
      last.frame_id = request.frame_id;
    } else {
      // An increment behind a map file still waiting: after it, not in its place.
      waiting_.push_back(std::move(request));
    }
  }
  wake_.notify_one();
  return ahead;
}

void BuildQueue::run() {
  for (;;) {
    MapRequest request;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !waiting_.empty(); });
      if (stopping_) return;
      request = std::move(waiting_.front());
      waiting_.pop_front();
    }
    build_(std::move(request));
  }
}

}  // namespace skelgraph::ros_node
