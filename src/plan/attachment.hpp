#pragma once
// Joining a free point to the graph: the nearest vertex a collision-free segment reaches.

#include "plan/clearance_field.hpp"
#include "plan/vertex_index.hpp"
#include "skelgraph/distance_map.hpp"

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

namespace skelgraph::plan {

/// Candidate vertices of one point, nearest first, each checked for visibility at most once.
/// Looks at the 10 nearest and widens to the 64 nearest only when those are not enough, as
/// most queries are answered by the first or second candidate.
class Attacher {
 public:
  static constexpr std::uint32_t kAnyComponent = std::numeric_limits<std::uint32_t>::max();
  static constexpr std::size_t kFirstCandidates = 10;
  static constexpr std::size_t kMaxCandidates = 64;

  /// `component` maps vertex id -> component id. All references must outlive the Attacher.
  Attacher(const VertexIndex& index, const std::vector<std::uint32_t>& component,
           SegmentChecker& checker, double margin);

  /// Starts over for a new point.
  void reset(const Vec3& point);

  /// The nearest candidate in `component` (any if kAnyComponent) whose segment to the point
  /// keeps the margin; nullopt if none of the candidates qualifies.
  std::optional<std::uint32_t> find(std::uint32_t component = kAnyComponent);

 private:
  enum class Seen : std::uint8_t { Unknown, Visible, Blocked };
  void widen();

  const VertexIndex* index_;
  const std::vector<std::uint32_t>* component_;
  SegmentChecker* checker_;
  double margin_;
  Vec3 point_ = Vec3::Zero();
  bool widened_ = false;
  std::vector<std::uint32_t> ids_;
  std::vector<double> squared_distances_;
  std::vector<Seen> seen_;
  std::vector<std::uint32_t> old_ids_;
  std::vector<Seen> old_seen_;
};

}  // namespace skelgraph::plan
