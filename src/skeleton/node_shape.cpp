#include "skeleton/node_shape.hpp"

#include "skeleton/geometry.hpp"
#include "skeleton/sphere_hull.hpp"
#include "skeleton/subset_hull.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace skelgraph::detail {

namespace {

bool onPlane(const RayVertex& v) {
  return v.target == HitTarget::Floor || v.target == HitTarget::Ceiling;
}

double angleDeg(const Vec3& a, const Vec3& b) {
  const double c = std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0);
  return std::acos(c) * 180.0 / std::numbers::pi;
}

// Drops the one farthest vertex if it is more than 30% above the group's mean distance, and
// the one nearest if more than 30% below (docs/algorithm.md "Grouping").
constexpr double kOutlierAboveMean = 1.3;
constexpr double kOutlierBelowMean = 0.7;
void dropOutliers(std::vector<std::uint32_t>& group, const NodeRays& rays) {
  double mean = 0;
  for (auto i : group) mean += rays.vertices[i].length;
  mean /= double(group.size());
  auto by_length = [&](std::uint32_t a, std::uint32_t b) {
    return rays.vertices[a].length < rays.vertices[b].length;
  };
  const auto nearest = *std::min_element(group.begin(), group.end(), by_length);
  const auto farthest = *std::max_element(group.begin(), group.end(), by_length);
  std::erase_if(group, [&](std::uint32_t i) {
    return (i == farthest && rays.vertices[i].length > kOutlierAboveMean * mean) ||
           (i == nearest && rays.vertices[i].length < kOutlierBelowMean * mean);
  });
}

// Connected pieces (sharing an edge) of the facets flagged in `selected`, each ascending.
template <class Neighbours>
std::vector<std::vector<std::uint32_t>> connectedPieces(const std::vector<bool>& selected,
                                                        const Neighbours& nbrs) {
  std::vector<std::vector<std::uint32_t>> pieces;
  std::vector<bool> seen(selected.size(), false);
  for (std::uint32_t f = 0; f < selected.size(); ++f) {
    if (!selected[f] || seen[f]) continue;
    std::vector<std::uint32_t> piece{f};
    seen[f] = true;
    for (std::size_t head = 0; head < piece.size(); ++head) {
      for (auto g : nbrs[piece[head]]) {
        if (selected[g] && !seen[g]) {
          seen[g] = true;
          piece.push_back(g);
        }
      }
    }
    std::sort(piece.begin(), piece.end());
    pieces.push_back(std::move(piece));
  }
  return pieces;
}

// The facets across each facet's three edges, sorted, when they are three distinct others for
// every facet (a closed hull); empty otherwise. Triples in one array, where a list per facet
// took an allocation each (132 facets a node on the 60 m maze).
FacetTriples threeNeighbours(const std::vector<std::array<std::uint32_t, 3>>& across) {
  FacetTriples nbrs(across.size());
  for (std::size_t f = 0; f < across.size(); ++f) {
    auto a = across[f];
    std::sort(a.begin(), a.end());
    if (a[2] == Polyhedron::kNoFacet || a[0] == a[1] || a[1] == a[2] || a[0] == f || a[1] == f ||
        a[2] == f) {
      return {};
    }
    nbrs[f] = a;
  }
  return nbrs;
}

// Any mesh: the facets sharing an edge with each facet, sorted.
FacetLists neighboursBySharedEdges(const std::vector<std::array<std::uint32_t, 3>>& facets) {
  // Every edge as (low vertex, high vertex, facet), sorted: the facets of one edge are then
  // adjacent (a flat sort; a map of edges cost a fifth of the node shape's time).
  std::vector<std::array<std::uint32_t, 3>> edges;
  edges.reserve(3 * facets.size());
  for (std::uint32_t f = 0; f < facets.size(); ++f) {
    for (std::size_t e = 0; e < 3; ++e) {
      const auto a = facets[f][e], b = facets[f][(e + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), f});
    }
  }
  std::sort(edges.begin(), edges.end());
  std::vector<std::vector<std::uint32_t>> nbrs(facets.size());
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j][0] == edges[i][0] && edges[j][1] == edges[i][1]) ++j;
    for (std::size_t x = i; x < j; ++x)
      for (std::size_t y = i; y < j; ++y)
        if (x != y) nbrs[edges[x][2]].push_back(edges[y][2]);
    i = j;
  }
  for (auto& n : nbrs) std::sort(n.begin(), n.end());
  return nbrs;
}

}  // namespace

FacetLists facetNeighbours(const std::vector<std::array<std::uint32_t, 3>>& facets) {
  // Where every facet has three distinct facets across its edges (a closed hull), those.
  if (const auto closed = threeNeighbours(facetsAcrossEdges(facets));
      !closed.empty() || facets.empty()) {
    FacetLists lists;
    for (const auto& t : closed) lists.emplace_back(t.begin(), t.end());
    return lists;
  }
  return neighboursBySharedEdges(facets);
}

std::vector<BorderGroup> groupBorderVertices(
    const NodeRays& rays, const DirectionMesh& mesh,
    const std::function<bool(const Vec3&)>& midpoint_clear) {
  const std::size_t n = rays.vertices.size();
  std::vector<int> region(n, -1);
  std::vector<BorderGroup> groups;
  int next_region = 0;
  for (std::uint32_t seed = 0; seed < n; ++seed) {
    if (rays.vertices[seed].black || region[seed] >= 0) continue;
    // Flood fill through the direction mesh; neighbours join only through clear space.
    std::vector<std::uint32_t> whites{seed};
    region[seed] = next_region;
    for (std::size_t head = 0; head < whites.size(); ++head) {
      const auto j = whites[head];
      for (auto k : mesh.neighbours[j]) {
        if (rays.vertices[k].black || region[k] >= 0) continue;
        const Vec3 mid = 0.5 * (rays.vertices[j].probe + rays.vertices[k].probe);
        if (!midpoint_clear(mid)) continue;
        region[k] = next_region;
        whites.push_back(k);
      }
    }
    ++next_region;
    std::vector<std::uint32_t> border;
    for (auto w : whites)
      for (auto k : mesh.neighbours[w])
        if (rays.vertices[k].black) border.push_back(k);
    std::sort(border.begin(), border.end());
    border.erase(std::unique(border.begin(), border.end()), border.end());
    if (border.size() < 3) continue;
    dropOutliers(border, rays);
    Vec3 open = Vec3::Zero();
    for (auto w : whites) open += mesh.directions[w];
    groups.push_back({std::move(border), open.norm() > 1e-9 ? Vec3(open.normalized()) : open});
  }
  return groups;
}

template <class Neighbours>
std::vector<std::vector<std::uint32_t>> splitFrontierPiece(const std::vector<std::uint32_t>& piece,
                                                           const std::vector<Vec3>& normals,
                                                           const Neighbours& facet_neighbours,
                                                           const SkeletonParams& params) {
  const auto max_facets = std::size_t(params.max_facets_grouped);
  std::vector<std::vector<std::uint32_t>> out;
  // Per facet: outside the piece, in it and not yet in a frontier, or in one. A table over
  // the hull's facets, where a map of the piece's facets took an allocation per facet.
  enum : std::uint8_t { kOutside, kUnassigned, kAssigned };
  std::vector<std::uint8_t> state(facet_neighbours.size(), kOutside);
  for (auto f : piece) state[f] = kUnassigned;
  auto neighbours_in_piece = [&](std::uint32_t f) {
    std::size_t count = 0;
    for (auto g : facet_neighbours[f]) count += state[g] != kOutside;
    return count;
  };

  if (piece.size() <= max_facets) {
    // A small piece is one frontier, except poorly attached facets facing elsewhere.
    Vec3 mean = Vec3::Zero();
    for (auto f : piece) mean += normals[f];
    std::vector<std::uint32_t> main;
    for (auto f : piece) {
      if (neighbours_in_piece(f) < 2 && angleDeg(normals[f], mean) > 72.0) {
        out.push_back({f});
      } else {
        main.push_back(f);
      }
    }
    if (!main.empty()) out.insert(out.begin(), std::move(main));
    return out;
  }

  // A large piece: region growing on the running mean normal, at most max_facets each.
  const double max_angle = 180.0 / params.frontier_split_threshold;
  for (auto seed : piece) {
    if (state[seed] != kUnassigned) continue;
    std::vector<std::uint32_t> frontier{seed};
    state[seed] = kAssigned;
    Vec3 sum = normals[seed];
    for (std::size_t head = 0; head < frontier.size() && frontier.size() < max_facets; ++head) {
      for (auto g : facet_neighbours[frontier[head]]) {
        if (state[g] != kUnassigned) continue;
        if (angleDeg(normals[g], sum) > max_angle) continue;
        state[g] = kAssigned;
        frontier.push_back(g);
        sum += normals[g];
        if (frontier.size() >= max_facets) break;
      }
    }
    std::sort(frontier.begin(), frontier.end());
    out.push_back(std::move(frontier));
  }
  return out;
}

template <class Neighbours>
void placeFrontier(Frontier& frontier, const Polyhedron& poly, const Neighbours& facet_neighbours) {
  auto centroid = [&](std::uint32_t f) {
    const auto& t = poly.facets[f];
    return Vec3((poly.vertices[t[0]] + poly.vertices[t[1]] + poly.vertices[t[2]]) / 3.0);
  };
  Vec3 normal = Vec3::Zero(), mean = Vec3::Zero();
  for (auto f : frontier.facets) {
    normal += poly.normals[f];
    mean += centroid(f);
  }
  mean /= double(frontier.facets.size());
  frontier.normal =
      normal.norm() > 1e-9 ? Vec3(normal.normalized()) : poly.normals[frontier.facets.front()];

  // Centre: where the line through the mean of the facet centres, along the normal, crosses
  // one of the facets (the crossing nearest the mean).
  double best_t = HUGE_VAL;
  bool found = false;
  for (auto f : frontier.facets) {
    const auto& t = poly.facets[f];
    const Vec3& a = poly.vertices[t[0]];
    const double denom = frontier.normal.dot(poly.normals[f]);
    if (std::abs(denom) < 1e-9) continue;
    const double s = (a - mean).dot(poly.normals[f]) / denom;
    const Vec3 q = mean + s * frontier.normal;
    if (std::abs(s) < std::abs(best_t) &&
        projectsInsideTriangle(q, a, poly.vertices[t[1]], poly.vertices[t[2]])) {
      best_t = s;
      frontier.center = q;
      frontier.projection_facet = f;
      found = true;
    }
  }
  if (!found) {  // fall back to the facet whose normal is closest to the frontier's
    double best_dot = -2;
    for (auto f : frontier.facets) {
      const double d = poly.normals[f].dot(frontier.normal);
      if (d > best_dot) {
        best_dot = d;
        frontier.projection_facet = f;
      }
    }
    frontier.center = centroid(frontier.projection_facet);
  }
  frontier.neighbour_facets.clear();
  for (auto g : facet_neighbours[frontier.projection_facet]) {
    if (std::binary_search(frontier.facets.begin(), frontier.facets.end(), g)) {
      frontier.neighbour_facets.push_back(g);
    }
  }
}

template std::vector<std::vector<std::uint32_t>> splitFrontierPiece(
    const std::vector<std::uint32_t>&, const std::vector<Vec3>&, const FacetLists&,
    const SkeletonParams&);
template std::vector<std::vector<std::uint32_t>> splitFrontierPiece(
    const std::vector<std::uint32_t>&, const std::vector<Vec3>&, const FacetTriples&,
    const SkeletonParams&);
template void placeFrontier(Frontier&, const Polyhedron&, const FacetLists&);
template void placeFrontier(Frontier&, const Polyhedron&, const FacetTriples&);

namespace {

// The frontiers of a node's polyhedron (its facets' groups, then the blind ones), given the
// facets' adjacency.
template <class Neighbours>
void addFrontiers(NodeShape& shape, const NodeRays& rays, const std::vector<std::uint32_t>& kept,
                  const std::vector<BorderGroup>& groups, const Neighbours& nbrs,
                  const SkeletonParams& params) {
  const std::size_t n = rays.vertices.size();
  const Polyhedron& poly = shape.polyhedron;
  const std::size_t facet_count = poly.facets.size();
  auto ray_of = [&](std::uint32_t facet, int corner) {
    return kept[poly.facets[facet][std::size_t(corner)]];
  };
  std::vector<bool> all_on_plane(facet_count), assigned(facet_count, false);
  for (std::uint32_t f = 0; f < facet_count; ++f) {
    all_on_plane[f] = onPlane(rays.vertices[ray_of(f, 0)]) &&
                      onPlane(rays.vertices[ray_of(f, 1)]) && onPlane(rays.vertices[ray_of(f, 2)]);
  }

  auto add_frontiers = [&](const std::vector<bool>& selected, bool blind, bool split,
                           const Vec3& open_direction) {
    for (const auto& piece : connectedPieces(selected, nbrs)) {
      auto parts = split ? splitFrontierPiece(piece, poly.normals, nbrs, params)
                         : std::vector<std::vector<std::uint32_t>>{piece};
      for (auto& part : parts) {
        for (auto f : part) assigned[f] = true;
        Frontier fr;
        fr.facets = std::move(part);
        fr.blind = blind;
        fr.open_direction = open_direction;
        shape.frontiers.push_back(std::move(fr));
      }
    }
  };

  // Frontier facets of each group: all three vertices in the group.
  for (const auto& g : groups) {
    std::vector<bool> member(n, false);
    for (auto i : g.vertices) member[i] = true;
    std::vector<bool> selected(facet_count, false);
    for (std::uint32_t f = 0; f < facet_count; ++f) {
      selected[f] = !assigned[f] && !all_on_plane[f] && member[ray_of(f, 0)] &&
                    member[ray_of(f, 1)] && member[ray_of(f, 2)];
    }
    add_frontiers(selected, false, true, g.open_direction);
  }

  // Blind frontiers: facets with a large jump of vertex distance on two of their edges.
  std::vector<bool> jump(facet_count, false);
  for (std::uint32_t f = 0; f < facet_count; ++f) {
    if (assigned[f] || all_on_plane[f]) continue;
    int jumps = 0;
    for (int e = 0; e < 3; ++e) {
      const double la = rays.vertices[ray_of(f, e)].length;
      const double lb = rays.vertices[ray_of(f, (e + 1) % 3)].length;
      if (std::max(la, lb) > params.frontier_jump_threshold * std::min(la, lb)) ++jumps;
    }
    jump[f] = jumps >= 2;
  }
  add_frontiers(jump, true, false, Vec3::Zero());

  for (auto& fr : shape.frontiers) {
    placeFrontier(fr, poly, nbrs);
    if (fr.blind) fr.open_direction = fr.normal;
  }
  std::stable_sort(
      shape.frontiers.begin(), shape.frontiers.end(),
      [](const Frontier& a, const Frontier& b) { return a.facets.size() > b.facets.size(); });
}

}  // namespace

std::optional<NodeShape> buildNodeShape(const NodeRays& rays, const DirectionMesh& mesh,
                                        const SkeletonParams& params,
                                        const std::function<bool(const Vec3&)>& midpoint_clear) {
  const std::size_t n = rays.vertices.size();
  const auto groups = groupBorderVertices(rays, mesh, midpoint_clear);

  std::vector<bool> grouped(n, false), borders_white(n, false);
  for (const auto& g : groups)
    for (auto i : g.vertices) grouped[i] = true;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (rays.vertices[i].black) continue;
    for (auto k : mesh.neighbours[i]) borders_white[k] = true;
  }

  // Polyhedron vertices: the black vertices, except those on the floor/ceiling planes that
  // neither border a white region nor neighbour a grouped vertex.
  std::vector<std::uint32_t> kept;
  for (std::uint32_t i = 0; i < n; ++i) {
    const RayVertex& v = rays.vertices[i];
    if (!v.black) continue;
    bool keep = !onPlane(v) || borders_white[i];
    for (auto k : mesh.neighbours[i]) keep = keep || grouped[k];
    if (keep) kept.push_back(i);
  }
  if (kept.size() < 4) return std::nullopt;

  std::vector<Vec3> unit;
  unit.reserve(kept.size());
  for (auto i : kept) unit.push_back(mesh.directions[i]);  // projection on the unit sphere
  NodeShape shape;
  Polyhedron& poly = shape.polyhedron;
  // The hull from the mesh's own, by deleting the directions not kept (subset_hull.hpp),
  // where at most 40 % are deleted. Beyond, the kept ones may lie within a hemisphere,
  // whose hull the deletion gives up on (mine_ramp_crop: most of its nodes past half), and
  // building the hull anew costs less anyway.
  std::optional<HullTriangles> from_mesh;
  if (10 * (mesh.directions.size() - kept.size()) <= 4 * mesh.directions.size())
    from_mesh = subsetHull(mesh, kept, unit);
  try {
    poly.facets = from_mesh ? std::move(*from_mesh) : sphereHull(unit);
  } catch (const std::runtime_error&) {
    return std::nullopt;
  }
  poly.center = rays.origin;
  for (auto i : kept) poly.vertices.push_back(rays.vertices[i].position);
  poly.finalize();

  // From the adjacency finalize found for the inside test.
  if (auto closed = threeNeighbours(poly.across); !closed.empty()) {
    addFrontiers(shape, rays, kept, groups, closed, params);
  } else {
    addFrontiers(shape, rays, kept, groups, neighboursBySharedEdges(poly.facets), params);
  }
  return shape;
}

}  // namespace skelgraph::detail
