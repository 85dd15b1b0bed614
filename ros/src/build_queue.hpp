#pragma once
// Builds maps one after another on a worker thread. A map that arrives during a build waits;
// one that arrives while another waits replaces it, as only the newest map matters, or, for
// maps that are increments of one map, is appended to it (one update with both gives the
// same graph as two).

#include "skelgraph/types.hpp"

#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace skelgraph::ros_node {

/// A map to build: a file, or points received on a topic.
struct MapRequest {
  std::string file;  ///< set: read this map file; empty: use `cloud`
  PointCloud cloud;
  std::string frame_id;            ///< the frame the graph will be in
  std::string source;              ///< file path or topic, for the logs and the graph's meta
  std::size_t skipped_points = 0;  ///< non-finite points left out of `cloud`
};

class BuildQueue {
 public:
  /// Starts the worker, which calls `build` for each request taken. `increments`: requests
  /// waiting together are merged (points appended) instead of the newest replacing.
  explicit BuildQueue(std::function<void(MapRequest)> build, bool increments = false);
  /// Lets a running build finish, drops a waiting one, joins the worker.
  ~BuildQueue();
  BuildQueue(const BuildQueue&) = delete;
  BuildQueue& operator=(const BuildQueue&) = delete;

  /// Queues `request`; returns true when one was still waiting (and was replaced or merged).
  bool submit(MapRequest request);

 private:
  void run();

  std::function<void(MapRequest)> build_;
  bool increments_ = false;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<MapRequest> waiting_;
  bool stopping_ = false;
  std::thread worker_;  // last: starts once everything above exists
};

}  // namespace skelgraph::ros_node
