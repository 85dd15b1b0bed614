// The voxel filter's set of cells against std::set: the same answer for every cell, in
// sweeps (the bricks' fast path), scattered, negative and far beyond the packed reach.

#include "online/voxel_set.hpp"

#include <gtest/gtest.h>

#include <random>
#include <set>

namespace skelgraph {
namespace {

TEST(VoxelSet, AnswersAsAnOrderedSetOfCells) {
  detail::VoxelSet voxels;
  std::set<detail::VoxelSet::Key> reference;
  std::mt19937 rng(5);
  std::uniform_int_distribution<std::int64_t> near(-40, 40);
  std::uniform_int_distribution<std::int64_t> far(-(std::int64_t(1) << 40), std::int64_t(1) << 40);
  const auto check = [&](const detail::VoxelSet::Key& k) {
    ASSERT_EQ(voxels.insert(k), reference.insert(k).second);
  };
  for (int sweep = 0; sweep < 200; ++sweep) {  // rows of cells, as a scan's rays give
    const detail::VoxelSet::Key start{near(rng), near(rng), near(rng)};
    for (std::int64_t i = 0; i < 30; ++i) check({start[0] + i, start[1], start[2] + i / 7});
  }
  for (int i = 0; i < 20000; ++i) check({near(rng), near(rng), near(rng)});  // many repeats
  for (int i = 0; i < 2000; ++i) check({far(rng), near(rng), far(rng)});
  for (const std::int64_t edge : {(std::int64_t(1) << 23) - 1, std::int64_t(1) << 23,
                                  -(std::int64_t(1) << 23), -(std::int64_t(1) << 23) - 1}) {
    check({edge, 0, 0});
    check({edge, 0, 0});
    check({0, edge, -1});
  }
  EXPECT_EQ(voxels.size(), reference.size());
}

}  // namespace
}  // namespace skelgraph
