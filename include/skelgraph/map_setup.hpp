#pragma once
// Automatic set-up of real scans: floor and ceiling from a height histogram, bounds from
// the map, downsampling of dense clouds, statistical outlier removal, and the resolution a
// cloud was sampled at. No hand tuning of bounds and start for the common case.

#include "skelgraph/types.hpp"

#include <cmath>
#include <cstddef>
#include <optional>

namespace skelgraph {

/// Horizontal surfaces found in a cloud's height histogram.
struct FloorCeiling {
  std::optional<double> floor;    ///< z of the lowest dense layer in the lower half (m)
  std::optional<double> ceiling;  ///< z of the highest dense layer in the upper half (m)
  /// Lowest z of a point that is not a stray (at least 3 points in the 1.5 m block of 0.5 m
  /// cells around it).
  double z_low = 0;
  double z_high = 0;  ///< highest z of a point that is not a stray
  /// z of the underside of a canopy (canopyBase), found only where no ceiling is.
  std::optional<double> canopy;
};

/// Histogram of z in bins of `bin` m between the robust extremes. A bin is a "layer" when it
/// holds at least 2.5 times the mean bin count and at least 25% of the fullest bin: floors
/// and ceilings are planes, so their bins stand out; walls spread evenly over all heights.
/// The floor is the lowest layer in the lower half, kept only if at most 0.5% of the points
/// lie below it, not counting the bin just below (the layer's own spread; the ceiling
/// likewise from the top): a sloping mine's middle layers are neither, nor the flat part of
/// a cave roof that rises at one end.
/// A cave or a scan without a ceiling gives no layer there (nullopt). Precondition: not
/// empty.
FloorCeiling detectFloorCeiling(const PointCloud& cloud, double bin = 0.1);

/// The underside of a forest's canopy: the lowest height (m) where at least 30 % of the
/// cloud's 1 m x 1 m columns hold foliage, above an open understorey (2 m of height, the
/// ground's layer excluded, where at most 20 % of the columns hold points: trunks). Foliage is
/// a volume of scattered returns, not a surface: the columns there hold points over at
/// least 0.75 m of the 2 m above the height (median), which a cave's roof or a ceiling
/// (one surface per column) never does. nullopt without one, and on a slope whose canopy
/// follows the ground (no height is open beneath it everywhere).
std::optional<double> canopyBase(const PointCloud& cloud, double z_low, double z_high);

/// Bounds for building: the cloud's x/y box, and z from just below the floor (or the robust
/// lowest z) to just above the ceiling (or just below the canopy, or the robust highest z);
/// `margin` (m) on each side.
/// Points outside (strays under the floor, above the roof) still count as obstacles.
Aabb suggestBounds(const PointCloud& cloud, const FloorCeiling& layers, double margin);

/// The fraction of the cloud's 1 m x 1 m columns (those holding points) whose lowest points
/// form a surface: at least half of the column's 16 cells of 0.25 m hold a point within
/// 0.3 m of the column's bottom (its fourth lowest point: strays under a floor ignored). A scan
/// with ground has it nearly everywhere, slopes included (a sparse indoor scan with holes in its
/// floor about half); a forest scanned without its ground (trunks and canopy) nearly nowhere. 0 for
/// an empty cloud. Only the points below `below` count (under a canopy, whose underside can
/// look like a surface).
double groundCoverage(const PointCloud& cloud, double below = HUGE_VAL);

/// Median distance from a point to its nearest neighbour over a deterministic sample of at
/// most `samples` points (every k-th): the spacing the map was sampled at. 0 for < 2 points.
double estimateResolution(const PointCloud& cloud, std::size_t samples = 20000);

/// One point per cubic voxel of side `voxel`: the first point of each voxel in cloud order
/// (a real measurement, not an average; deterministic). Every dropped point is within
/// voxel * sqrt(3) of a kept one.
PointCloud voxelDownsample(const PointCloud& cloud, double voxel);

/// Statistical outlier removal: drops points whose mean distance to their k nearest
/// neighbours exceeds both mean + std_ratio * stddev of that quantity over the cloud and
/// median_factor times its median (k-d tree from nanoflann). Isolated points (people walking
/// through a scan, dust) go; surfaces stay. The median's share matters where the spacing
/// varies little: mean + 2 stddev is then barely above the median and cuts into thin
/// structure (a pole's points have half the near neighbours a wall's have) and sparse far
/// walls, and a graph of what is left passes through the points it dropped.
PointCloud removeOutliers(const PointCloud& cloud, int k = 8, double std_ratio = 2.0,
                          double median_factor = 4.0);

}  // namespace skelgraph
