#include "plan/vertex_index.hpp"

#include <nanoflann.hpp>

#include <algorithm>

namespace skelgraph::plan {
namespace {

struct PositionsAdaptor {
  const std::vector<Vec3>* positions;
  std::size_t kdtree_get_point_count() const { return positions->size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*positions)[i][int(dim)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PositionsAdaptor>,
                                        PositionsAdaptor, 3, std::uint32_t>;

}  // namespace

struct VertexIndex::Tree {
  std::vector<Vec3> positions;
  PositionsAdaptor adaptor;
  KdTree tree;
  explicit Tree(std::vector<Vec3> p)
      : positions(std::move(p)),
        adaptor{&positions},
        tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10)) {
    if (!positions.empty()) tree.buildIndex();
  }
};

VertexIndex::VertexIndex(std::vector<Vec3> positions)
    : tree_(std::make_unique<Tree>(std::move(positions))) {}
VertexIndex::~VertexIndex() = default;
VertexIndex::VertexIndex(VertexIndex&&) noexcept = default;
VertexIndex& VertexIndex::operator=(VertexIndex&&) noexcept = default;

std::size_t VertexIndex::size() const {
  return tree_->positions.size();
}
const std::vector<Vec3>& VertexIndex::positions() const {
  return tree_->positions;
}

void VertexIndex::nearest(const Vec3& p, std::size_t k, std::vector<std::uint32_t>& ids,
                          std::vector<double>& squared_distances) const {
  k = std::min(k, size());
  ids.resize(k);
  squared_distances.resize(k);
  if (k == 0) return;
  const double query[3] = {p.x(), p.y(), p.z()};
  nanoflann::KNNResultSet<double, std::uint32_t, std::size_t> result(k);
  result.init(ids.data(), squared_distances.data());
  tree_->tree.findNeighbors(result, query, nanoflann::SearchParams(0, 0.0f, true));
  ids.resize(result.size());
  squared_distances.resize(result.size());
}

void VertexIndex::withinRadius(const Vec3& p, double radius,
                               std::vector<std::pair<std::uint32_t, double>>& out) const {
  out.clear();
  if (size() == 0) return;
  const double query[3] = {p.x(), p.y(), p.z()};
  // nanoflann's L2 metric works in squared distances, radius included.
  tree_->tree.radiusSearch(query, radius * radius, out, nanoflann::SearchParams(0, 0.0f, true));
}

}  // namespace skelgraph::plan
