#pragma once
// Every polyhedron built so far, as obstacles for later rays (paper Alg. 1 line 17, "B.push").
// The authors sample points on each polyhedron and loop over per-polyhedron k-d trees at
// every ray step; we answer the same questions exactly instead: ray-triangle intersection
// and an inside test for star-shaped polyhedra, through one uniform hash grid over all
// triangles, so a query costs the same however many polyhedra exist.

#include "skeleton/cell_table.hpp"
#include "skelgraph/types.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace skelgraph::detail {

/// A star-shaped polyhedron: every facet is seen from `center` without occlusion.
struct Polyhedron {
  Vec3 center = Vec3::Zero();
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> facets;
  std::vector<Vec3> normals;  ///< outward unit normal per facet
  double inner_radius = 0;    ///< ball about center that is surely inside (0 unless cones_tile)
  double outer_radius = 0;    ///< ball about center that surely contains it
  /// Box of the vertices and center: a point inside lies between center and a facet.
  Vec3 box_min = Vec3::Zero(), box_max = Vec3::Zero();
  /// Where facetToward's walk starts, per cell of a cube map of directions (kStartCells a
  /// face side): a facet whose centroid lies in that cell, so that the walk is short.
  static constexpr int kStartCells = 3;
  std::array<std::uint32_t, 6 * kStartCells * kStartCells> start_facet{};
  /// Per facet and edge e (corners e, e + 1): the facet across it, or kNoFacet.
  std::vector<std::array<std::uint32_t, 3>> across;
  static constexpr std::uint32_t kNoFacet = 0xffffffffu;
  /// Every facet winds the same way seen from center: their cones from center tile the
  /// sphere of directions (center inside the hull of the vertex directions), each direction
  /// in one cone. Not so when all vertices lie to one side of center; the inside test then
  /// takes the first facet the ray from center crosses, in facet order.
  bool cones_tile = false;

  /// Fills normals (oriented away from center), the two radii and the facet adjacency.
  void finalize();
  /// Exact inside test through the facet that the direction center -> p passes: found by a
  /// walk over the facets where their cones tile (cones_tile), else the first in order.
  bool contains(const Vec3& p) const;
  /// The facet whose cone from center holds unit direction `dir`, by walking across the
  /// edge that separates the current facet from it; kNoFacet if the walk fails (open mesh,
  /// a direction on an edge that rounding bounces between two facets).
  std::uint32_t facetToward(const Vec3& dir) const;
  /// The cube-map cell of a direction (any length; 0 for a zero one), an index into
  /// start_facet.
  static std::size_t startCell(const Vec3& dir);
  /// The least distance along unit `dir` from center at which a facet is crossed (the
  /// facets' rayTriangle, up to outer_radius + 1); nullopt if none is. Where the cones tile
  /// only the facets sharing a corner with the one facetToward finds are tried: a facet that
  /// can be crossed holds dir in its cone, or on its rim within rounding, so it is that
  /// facet or touches it where dir passes. Elsewhere every facet.
  std::optional<double> crossing(const Vec3& dir) const;
};

/// Per facet and edge e (corners e, e + 1) the facet across it: by a table of directed edges
/// for a closed, consistently oriented mesh (what the hull gives), else by sorting the
/// edges, where an edge of exactly two facets joins them; Polyhedron::kNoFacet elsewhere.
std::vector<std::array<std::uint32_t, 3>> facetsAcrossEdges(
    const std::vector<std::array<std::uint32_t, 3>>& facets);

struct PolyhedronRayHit {
  double length = 0;
  std::uint32_t polyhedron = 0;
};

class PolyhedronStore {
 public:
  /// Polyhedra indexed by cells of `cell_size`; cells meeting `region` (where the
  /// polyhedra are expected) are looked up fastest, but any polyhedron may be added.
  explicit PolyhedronStore(double cell_size, const std::optional<Aabb>& region = std::nullopt);

  /// The store a build uses for polyhedra of node rays from inside `bounds`. Its cells are a
  /// fifth of the ray length (at least 0.5 m): that keeps both the cells a ray crosses and
  /// the triangles per cell few. With chunked cell lists a fifth and a sixth beat a quarter
  /// (the store's share of a maze60 build 13.9 -> 13.1 %, 6 alternating perf runs); an eighth
  /// spends more on registering triangles than the rays save. No answer of the store depends
  /// on the cell size. The flat cells cover the bounds grown by a ray and a metre, where the
  /// polyhedra lie (their rays start inside the bounds).
  static PolyhedronStore forBuild(const Aabb& bounds, double max_ray_length) {
    const Vec3 reach = Vec3::Constant(max_ray_length + 1);
    return PolyhedronStore(std::max(0.5, max_ray_length / 5.0),
                           Aabb{bounds.min - reach, bounds.max + reach});
  }

  /// Adds a polyhedron; its id is the number of polyhedra added before it.
  std::uint32_t add(Polyhedron polyhedron);
  const Polyhedron& operator[](std::uint32_t id) const { return polyhedra_[id]; }
  std::size_t size() const { return polyhedra_.size(); }

  /// Per-thread memory of one ray query: which triangles it has tested already.
  struct RayScratch {
    std::vector<std::uint32_t> visit_stamp;
    std::uint32_t stamp = 0;
  };

  /// First crossing of any polyhedron surface by the ray, within max_length.
  std::optional<PolyhedronRayHit> castRay(const Vec3& origin, const Vec3& dir,
                                          double max_length) const {
    return castRay(origin, dir, max_length, scratch_);
  }
  /// The same with the caller's scratch, so that threads can cast at once.
  std::optional<PolyhedronRayHit> castRay(const Vec3& origin, const Vec3& dir, double max_length,
                                          RayScratch& scratch) const;

  /// A ray cast in stages, for a caller that learns how far it needs the ray only after a
  /// first look (a node's rays: a crossing found near the origin bounds the obstacle ray,
  /// whose hit then bounds this one). The cells are walked in the same order as castRay
  /// walks them, and the answer is a least (length, polyhedron) over the triangles met, so
  /// hitWithin(reach) after walkTo(reach) is castRay(origin, dir, reach)'s answer, however
  /// the walk was split.
  class RayWalk {
   public:
    /// castRay(origin, dir, reach) for reach up to the walk's max_length, once walkTo has
    /// walked at least to min(reach, the crossing found).
    std::optional<PolyhedronRayHit> hitWithin(double reach) const {
      if (!best_ || best_->length > reach) return std::nullopt;
      return best_;
    }

    /// The crossing found, if no cell left to walk could hold a nearer one (it lies before
    /// the next cell's entry): then it is the answer for every reach from its length up.
    std::optional<PolyhedronRayHit> settled() const {
      if (!best_ || (!walked_out_ && !(best_->length < t_enter_))) return std::nullopt;
      return best_;
    }

   private:
    friend class PolyhedronStore;
    // No member initialisers: a node keeps a batch of walks that startRay fills.
    Vec3 origin_, dir_, t_max_, t_delta_;
    std::array<int, 3> cell_, step_;
    double max_length_, t_enter_;
    std::optional<PolyhedronRayHit> best_;
    std::uint32_t stamp_;
    bool walked_out_;  ///< the next cell lies beyond max_length
  };
  /// A walk of the ray from origin along dir (unit), up to max_length at most; nothing
  /// walked yet. The scratch must be the one given to walkTo.
  RayWalk startRay(const Vec3& origin, const Vec3& dir, double max_length,
                   RayScratch& scratch) const;
  /// Walks on through the cells the ray enters up to `reach` (or its crossing, if nearer).
  void walkTo(RayWalk& walk, double reach, RayScratch& scratch) const;

  double cellSize() const { return cell_size_; }

  /// The scratch castRay uses without one given (single-threaded callers only).
  RayScratch& ownScratch() const { return scratch_; }

  /// True if p is inside some polyhedron or closer than `margin` to a polyhedron surface;
  /// then `which`, if given, is set to one such polyhedron.
  bool near(const Vec3& p, double margin, std::uint32_t* which = nullptr) const;

  /// Takes polyhedron `id` out: no query sees it any more (a growing map put an obstacle in
  /// it). Its id stays taken.
  void remove(std::uint32_t id);
  bool removed(std::uint32_t id) const { return any_removed_ && removed_[id] != 0; }
  /// The polyhedra (not removed) that contain p, ascending.
  std::vector<std::uint32_t> containing(const Vec3& p) const;

 private:
  std::array<int, 3> cellOf(const Vec3& p) const;

  struct Triangle {
    Vec3 a, b, c;
    std::uint32_t polyhedron;
  };

  double cell_size_;
  std::vector<Polyhedron> polyhedra_;
  std::vector<Triangle> triangles_;
  CellTable triangle_cells_;
  CellTable polyhedron_cells_;
  mutable RayScratch scratch_;         ///< for single-threaded callers
  std::vector<std::uint8_t> removed_;  ///< per polyhedron; sized on the first removal
  bool any_removed_ = false;
};

}  // namespace skelgraph::detail
