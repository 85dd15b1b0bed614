#include "build_queue.hpp"

#include <utility>

namespace skelgraph::ros_node {

BuildQueue::BuildQueue(std::function<void(MapRequest)> build, Waiting mode)
    : build_(std::move(build)), mode_(mode), worker_([this] { run(); }) {}

BuildQueue::~BuildQueue() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    waiting_.clear();
  }
  wake_.notify_all();
  worker_.join();
}

Submitted BuildQueue::submit(MapRequest request) {
  Submitted done;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    done.ahead = waiting_.size();
    if (mode_ == Waiting::Newest && !waiting_.empty()) {
      waiting_.back() = std::move(request);
      done.action = Submitted::Action::Replaced;
    } else if (mode_ == Waiting::Merged && !waiting_.empty() && waiting_.back().file.empty() &&
               request.file.empty()) {
      MapRequest& last = waiting_.back();
      last.cloud.points.insert(last.cloud.points.end(), request.cloud.points.begin(),
                               request.cloud.points.end());
      last.skipped_points += request.skipped_points;
      last.frame_id = request.frame_id;
      done.action = Submitted::Action::Merged;
    } else {
      // InTurn, or nothing to merge into (none waiting, or a map file, read in its turn).
      waiting_.push_back(std::move(request));
    }
  }
  wake_.notify_one();
  return done;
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
