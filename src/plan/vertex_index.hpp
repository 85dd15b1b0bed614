#pragma once
// Nearest-vertex queries over a graph's vertex positions (k-d tree, nanoflann).

#include "skelgraph/types.hpp"

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

namespace skelgraph::plan {

class VertexIndex {
 public:
  /// Indexes the positions (copied in); an empty set answers every query with nothing.
  explicit VertexIndex(std::vector<Vec3> positions);
  ~VertexIndex();
  VertexIndex(VertexIndex&&) noexcept;
  VertexIndex& operator=(VertexIndex&&) noexcept;

  /// The k nearest vertices (fewer if there are fewer), nearest first: ids and squared
  /// distances. The vectors are resized, so callers can reuse them without reallocating.
  void nearest(const Vec3& p, std::size_t k, std::vector<std::uint32_t>& ids,
               std::vector<double>& squared_distances) const;

  /// Every vertex within `radius` of p, nearest first, as (id, squared distance).
  void withinRadius(const Vec3& p, double radius,
                    std::vector<std::pair<std::uint32_t, double>>& out) const;

  std::size_t size() const;
  const std::vector<Vec3>& positions() const;

 private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
};

}  // namespace skelgraph::plan
