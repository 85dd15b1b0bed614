#pragma once
// A precomputed clearance field for the planner: the map's distance sampled on a regular
// grid of nodes, giving cheap LOWER bounds on the clearance of any point of the box, and
// obstacle points near every node ("witnesses") that prove a segment blocked. SegmentChecker
// uses it to answer segmentClear() with far fewer map queries and exactly the same answers.

#include "skelgraph/distance_map.hpp"
#include "skelgraph/memory_limit.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace skelgraph::plan {

/// The map's distance at the nodes bounds.min + resolution * (i, j, k) of a grid covering the
/// box, and the obstacle point that realises each. Nodes are filled lazily, on the first
/// lower bound that needs them (fillAll() fills every node up front), so building one costs
/// memory only.
///
/// Lower bounds, for p in the box, from the eight nodes c_i of p's cell with distances d_i:
/// - every map (1-Lipschitz distance, as segmentClear assumes): max_i (d_i - |p - c_i|);
/// - maps whose distance is the exact distance to a set of obstacles (concave_bound): the
///   squared distance minus |p|^2 is concave (a minimum of affine functions of p), so it is
///   at least its trilinear interpolation, which gives
///   d(p)^2 >= sum_i w_i d_i^2 - resolution^2 (u(1-u) + v(1-v) + w(1-w)),
///   with w_i the trilinear weights of p's cell coordinates (u, v, w). Off by about
///   resolution^2 / (2 d) rather than by up to half a cell diagonal.
/// Both are lowered by a small safety term that covers the rounding of the map's distances
/// (a k-d tree map searches in floats) and of the stored floats.
class ClearanceField {
 public:
  /// Throws std::invalid_argument for an invalid box or resolution, or more than max_nodes
  /// nodes, and MemoryLimitError (before allocating) when the nodes' kBytesPerNode exceed
  /// memory_limit_bytes.
  ClearanceField(const DistanceMap& map, const Aabb& box, double resolution, bool concave_bound,
                 std::size_t max_nodes, std::size_t memory_limit_bytes = kDefaultMemoryLimitBytes);

  /// A distance and a witness point, in floats.
  static constexpr std::size_t kBytesPerNode = 16;

  /// Inside the grid (the box, rounded up to whole cells).
  bool contains(const Vec3& p) const {
    return (p.array() >= min_.array()).all() && (p.array() <= max_.array()).all();
  }

  /// A lower bound on map.distance(p); -infinity outside the grid (or where the map gave NaN).
  double lowerBound(const Vec3& p);

  /// The cell holding p (an id for witnesses()). Precondition: contains(p).
  std::size_t cellIndex(const Vec3& p) const {
    double u = 0;
    double v = 0;
    double w = 0;
    return cellOf(p, u, v, w);
  }

  /// The witnesses (obstacle points) of a cell's eight nodes; `count` of them are valid.
  struct Witnesses {
    std::array<Vec3, 8> points;
    std::size_t count = 0;
  };
  void witnesses(std::size_t cell, Witnesses& out);

  /// Computes every node now (nodeCount() map queries).
  void fillAll();

  std::size_t nodeCount() const { return distance_.size(); }
  std::size_t filledCount() const { return filled_; }
  std::array<std::size_t, 3> dims() const { return {nx_, ny_, nz_}; }
  double resolution() const { return h_; }
  bool concaveBound() const { return concave_; }
  /// The safety term subtracted from every bound (m).
  double slack() const { return eps_; }

 private:
  // The cell of p and p's coordinates in it, each in [0, 1].
  std::size_t cellOf(const Vec3& p, double& u, double& v, double& w) const;
  float distance(std::size_t index) {
    const float d = distance_[index];
    if (d == d) return d;
    compute(index);
    return distance_[index];
  }
  void compute(std::size_t index);
  Vec3 position(std::size_t index) const;

  const DistanceMap* map_;
  Vec3 min_;
  Vec3 max_;
  double h_;
  bool concave_;
  double eps_;
  std::size_t nx_, ny_, nz_;             // nodes per axis (cells + 1)
  std::array<std::size_t, 8> corner_{};  // index offsets of a cell's eight nodes
  // Per node, apart so that the bounds touch only the distances: the map's distance (NaN
  // until computed), and the witness (NaN when the map gave none that can be trusted).
  std::vector<float> distance_;
  std::vector<std::array<float, 3>> witness_;
  std::size_t filled_ = 0;
};

/// segmentClear() and point clearance checks with the same answers as the plain ones
/// (skelgraph/clearance.hpp), cheaper when a ClearanceField covers the query:
/// - a stretch of the segment where the field's lower bound (or a map query) exceeds
///   margin + tolerance, plus the field's safety term, is clear: every sample segmentClear
///   would take there keeps its tolerance. No map query where the field vouches for it;
/// - an obstacle point (a node's witness, or the nearest point of a map query) closer than
///   the margin to the segment, or a map query below it, proves the segment blocked, and
///   then segmentClear rejects it too (it only accepts segments that keep the margin
///   everywhere);
/// - near obstacles it queries the map, stepping like segmentClear; where the segment's
///   first point is too close for the field to vouch for it (typically a start or goal near
///   the margin) it replays segmentClear's own samples until the field takes over;
/// - a stretch within about 2 mm of margin + tolerance, where segmentClear's verdict hangs
///   on the exact positions of its samples, is stepped over; unless the segment is proven
///   blocked further on, segmentClear itself then decides (rare: a grazing segment).
/// Without a field (or with an end outside it) it is segmentClear.
class SegmentChecker {
 public:
  /// `field` may be null. References must outlive the checker.
  SegmentChecker(const DistanceMap& map, ClearanceField* field, double tolerance = 1e-3);

  /// Same result as skelgraph::segmentClear(map, a, b, margin, tolerance).
  bool segmentClear(const Vec3& a, const Vec3& b, double margin);
  /// Same result as map.distance(p) >= margin.
  bool pointClear(const Vec3& p, double margin);

  /// What the checks cost, for tests and benchmarks.
  struct Stats {
    std::size_t segments = 0;
    std::size_t map_queries = 0;  ///< exact queries made by the checker (not the field's fills)
    std::size_t fallbacks = 0;    ///< segments handed to the plain segmentClear
  };
  const Stats& stats() const { return stats_; }
  void resetStats() { stats_ = {}; }

 private:
  const DistanceMap* map_;
  ClearanceField* field_;
  double tolerance_;
  Stats stats_;
  ClearanceField::Witnesses witnesses_;
};

}  // namespace skelgraph::plan
