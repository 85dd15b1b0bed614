"""Distances to a map's points with numpy alone (no scipy): the clearance of a point and of a
path, exact (point to segment), so that a path's check does not depend on a sampling step.
"""

import numpy as np


class MapPoints:
    def __init__(self, points):
        self.points = np.asarray(points, dtype=np.float64)

    def clearance(self, p):
        """Distance from p to the nearest map point."""
        d = self.points - np.asarray(p, dtype=np.float64)
        return float(np.sqrt(np.min(np.einsum("ij,ij->i", d, d))))

    def segment_clearance(self, a, b, margin):
        """Distance from the segment a-b to the nearest map point, looking only at points in
        the segment's box grown by a bit more than the margin (the answer is exact below that
        radius; a larger one means "at least the radius")."""
        a = np.asarray(a, dtype=np.float64)
        b = np.asarray(b, dtype=np.float64)
        radius = margin + 0.5
        lo = np.minimum(a, b) - radius
        hi = np.maximum(a, b) + radius
        inside = np.all((self.points >= lo) & (self.points <= hi), axis=1)
        near = self.points[inside]
        if len(near) == 0:
            return radius
        ab = b - a
        length2 = float(ab @ ab)
        if length2 == 0:
            t = np.zeros(len(near))
        else:
            t = np.clip((near - a) @ ab / length2, 0.0, 1.0)
        closest = a + t[:, None] * ab
        d = near - closest
        return min(radius, float(np.sqrt(np.min(np.einsum("ij,ij->i", d, d)))))

    def path_clearance(self, waypoints, margin):
        """The smallest clearance along a polyline (start, ..., goal)."""
        if len(waypoints) == 1:
            return self.clearance(waypoints[0])
        return min(self.segment_clearance(waypoints[i], waypoints[i + 1], margin)
                   for i in range(len(waypoints) - 1))


def free_queries(map_points, vertices, lo, hi, margin, count, seed):
    """count start/goal pairs of free points (clearance above the margin by 0.1 m, inside the
    box lo..hi): a third of the pairs two points drawn in the box (z from 0.4 m to 2 m), a third
    two graph vertices moved at random (0.3 m standard deviation each way), a third one of
    each. The same pairs for the same seed."""
    rng = np.random.default_rng(seed)
    lo = np.asarray(lo, dtype=np.float64)
    hi = np.asarray(hi, dtype=np.float64)
    z_lo = max(lo[2], 0.4)
    z_hi = min(hi[2], 2.0)
    vertices = np.asarray(vertices, dtype=np.float64)

    def free_point(from_vertex):
        for _ in range(1000):
            if from_vertex:
                p = vertices[rng.integers(len(vertices))] + rng.normal(0.0, 0.3, 3)
            else:
                p = np.array([rng.uniform(lo[0], hi[0]), rng.uniform(lo[1], hi[1]),
                              rng.uniform(z_lo, z_hi)])
            if np.all(p > lo) and np.all(p < hi) and map_points.clearance(p) > margin + 0.1:
                return p
        raise AssertionError("no free point found in 1000 tries")

    pairs = []
    for i in range(count):
        kind = i % 3  # random-random, vertex-vertex, random-vertex
        start = free_point(kind == 1)
        goal = free_point(kind != 0)
        pairs.append((start, goal))
    return pairs
