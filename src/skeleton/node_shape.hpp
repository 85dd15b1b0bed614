#pragma once
// Polyhedron construction and frontier identification (paper Sec. IV-D, Alg. 2;
// docs/algorithm.md "Polyhedron and frontiers").

#include "skeleton/directions.hpp"
#include "skeleton/node_rays.hpp"
#include "skeleton/polyhedron_store.hpp"
#include "skelgraph/params.hpp"

#include <functional>
#include <optional>
#include <vector>

namespace skelgraph::detail {

struct Frontier {
  std::vector<std::uint32_t> facets;            ///< facet indices of the owner's polyhedron
  Vec3 normal = Vec3::Zero();                   ///< mean outward normal (unit)
  Vec3 center = Vec3::Zero();                   ///< on one of its facets
  std::uint32_t projection_facet = 0;           ///< the facet the centre lies on
  std::vector<std::uint32_t> neighbour_facets;  ///< frontier facets sharing an edge with it
  bool blind = false;
  /// Mean direction (unit, from the node's origin) of the white rays of the region this
  /// frontier borders; the frontier normal for blind frontiers. Verification tries it first
  /// (ours): with few white rays (narrow corridors) the facet normals can be tilted far from
  /// the way out.
  Vec3 open_direction = Vec3::Zero();
};

/// Black vertices bordering one white region, and the mean direction of its white rays.
struct BorderGroup {
  std::vector<std::uint32_t> vertices;  ///< ray indices, ascending
  Vec3 open_direction = Vec3::Zero();
};

struct NodeShape {
  Polyhedron polyhedron;
  std::vector<Frontier> frontiers;  ///< larger first (paper: "sorted decreasingly")
};

/// Groups of black vertices bordering white regions (indices into the node's rays).
/// `midpoint_clear(p)` says whether p is clear by more than 2 x search_margin.
std::vector<BorderGroup> groupBorderVertices(
    const NodeRays& rays, const DirectionMesh& mesh,
    const std::function<bool(const Vec3&)>& midpoint_clear);

/// The facets next to each facet across an edge: lists for any mesh, or sorted triples for a
/// closed hull (three each, no allocation per facet). The two functions below take either
/// (instantiated for these two).
using FacetLists = std::vector<std::vector<std::uint32_t>>;
using FacetTriples = std::vector<std::array<std::uint32_t, 3>>;

/// Splits a connected piece of frontier facets into frontiers (size and normal-angle rules).
template <class Neighbours>
std::vector<std::vector<std::uint32_t>> splitFrontierPiece(const std::vector<std::uint32_t>& piece,
                                                           const std::vector<Vec3>& normals,
                                                           const Neighbours& facet_neighbours,
                                                           const SkeletonParams& params);

/// Normal, centre and projection facet of a set of facets of `polyhedron`.
template <class Neighbours>
void placeFrontier(Frontier& frontier, const Polyhedron& polyhedron,
                   const Neighbours& facet_neighbours);

/// Edge-adjacency of the facets of a triangle mesh, by the two ways buildNodeShape takes it
/// (triples across the edges of a closed hull, else shared edges), as lists.
FacetLists facetNeighbours(const std::vector<std::array<std::uint32_t, 3>>& facets);

/// Builds the node's star-shaped polyhedron and its frontiers; nullopt if too few vertices
/// remain for a hull.
std::optional<NodeShape> buildNodeShape(const NodeRays& rays, const DirectionMesh& mesh,
                                        const SkeletonParams& params,
                                        const std::function<bool(const Vec3&)>& midpoint_clear);

}  // namespace skelgraph::detail
