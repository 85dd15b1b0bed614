#pragma once
// Builds maps one after another on a worker thread. A map that arrives during a build waits.
// What one that arrives while another waits does depends on what the maps are (Waiting).

#include "skelgraph/types.hpp"

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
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

/// How requests that arrive while others wait are kept (BuildQueue's mode).
enum class Waiting {
  /// Whole maps: the newest replaces the one waiting, as only the newest map matters.
  Newest,
  /// Increments of one map whose graph does not depend on how they are grouped (the tile
  /// engine's): appended to the one waiting, one update with both.
  Merged,
  /// Increments of one map whose graph depends on the grouping (the local engine's): each
  /// waits its turn, so that the graphs are those of the increments one by one, in order.
  InTurn,
};

/// What submit did with a request.
struct Submitted {
  enum class Action {
    Queued,    ///< none was waiting, or it waits behind those that were (InTurn, a map file)
    Replaced,  ///< it took the place of the one waiting (Newest)
    Merged,    ///< its points were appended to the increment waiting (Merged)
  };
  Action action = Action::Queued;
  std::size_t ahead = 0;  ///< requests waiting before it came
};

class BuildQueue {
 public:
  /// Starts the worker, which calls `build` for each request taken.
  explicit BuildQueue(std::function<void(MapRequest)> build, Waiting mode = Waiting::Newest);
  /// Lets a running build finish, drops those waiting, joins the worker.
  ~BuildQueue();
  BuildQueue(const BuildQueue&) = delete;
  BuildQueue& operator=(const BuildQueue&) = delete;

  Submitted submit(MapRequest request);

 private:
  void run();

  std::function<void(MapRequest)> build_;
  const Waiting mode_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<MapRequest> waiting_;
  bool stopping_ = false;
  std::thread worker_;  // last: starts once everything above exists
};

}  // namespace skelgraph::ros_node
