// The office: one storey with floor and ceiling, a corridor along x and two rows of rooms on
// each side. Front rooms open onto the corridor, back rooms open into the front room before
// them, and a few doors between neighbouring rooms close loops.
//
// Preset "machine_hall": its 0.2 m search margin leaves a 0.6 m wide passage through the
// 1.0 m doors (the maze preset's 0.25 m leaves 0.5 m), and its 3 m rays reach across half a
// 6 m room. indoor_corridor's 2 m rays would need many more nodes per room.

#include "scenes/box_solids.hpp"
#include "scenes/scene_builders.hpp"
#include "scenes/scene_rng.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace skelgraph::scenes_detail {

namespace {

constexpr double kHeight = 2.7;  // m, floor to ceiling
constexpr double kCorridorWidth = 2.5;
constexpr double kRoomDepth = 6.0;
constexpr double kWall = 0.15;  // thickness
constexpr double kDoorWidth = 1.0;
constexpr double kDoorHeight = 2.1;
constexpr double kProbeZ = 1.2;

struct Span {
  double lo, hi;
  double mid() const { return 0.5 * (lo + hi); }
};

// Room widths along x: about 5 m each, jittered by +-20% and scaled to fill the length.
std::vector<Span> partition(double lo, double hi, SceneRng& rng) {
  const auto rooms = std::max<std::size_t>(2, std::size_t(std::lround((hi - lo) / 5.0)));
  std::vector<double> w(rooms);
  double sum = 0;
  for (double& x : w) sum += (x = rng.uniform(0.8, 1.2));
  std::vector<Span> out;
  double at = lo;
  for (const double x : w) {
    const double next = at + (hi - lo) * x / sum;
    out.push_back({at, next});
    at = next;
  }
  out.back().hi = hi;
  return out;
}

// A straight wall with door holes (each 1 m wide, with a lintel above). along_x: the wall
// runs along x at coordinate `at`, over [span.lo, span.hi]; doors are given by their centre.
void addWall(bool along_x, double at, Span span, std::vector<double> doors,
             std::vector<SolidBox>& boxes) {
  auto point = [&](double s) { return along_x ? Vec3(s, at, 0) : Vec3(at, s, 0); };
  std::sort(doors.begin(), doors.end());
  double from = span.lo;
  bool first = true;
  for (const double d : doors) {
    const double a = d - kDoorWidth / 2, b = d + kDoorWidth / 2;
    // The first piece overlaps the crossing wall at its start; pieces at a door end exactly
    // at the jamb so the door keeps its full width.
    SolidBox piece = wallBox(point(from), point(a), kWall, 0, kHeight, false);
    if (first) (along_x ? piece.min.x() : piece.min.y()) -= kWall / 2;
    boxes.push_back(piece);
    SolidBox lintel = wallBox(point(a), point(b), kWall, kDoorHeight, kHeight, false);
    lintel.faces |= kFaceZMin;  // the top of the door opening
    boxes.push_back(lintel);
    from = b;
    first = false;
  }
  SolidBox last = wallBox(point(from), point(span.hi), kWall, 0, kHeight, false);
  (along_x ? last.max.x() : last.max.y()) += kWall / 2;
  if (first) (along_x ? last.min.x() : last.min.y()) -= kWall / 2;
  boxes.push_back(last);
}

// A door centre inside a room's extent, at least 0.3 m of wall beside each jamb.
double doorIn(Span s, SceneRng& rng) {
  const double margin = kDoorWidth / 2 + kWall / 2 + 0.3;
  return rng.uniform(s.lo + margin, s.hi - margin);
}

struct Layout {
  std::vector<SolidBox> boxes;
  std::vector<Vec3> room_centres;
  std::size_t rooms = 0, doors = 0;
};

// One side of the corridor: sign = +1 (north, y > 0) or -1 (south).
void buildSide(double sign, double half_x, SceneRng& rng, Layout& out) {
  const double corridor = kCorridorWidth / 2 + kWall / 2;  // wall centre lines
  const double middle = corridor + kRoomDepth, back = middle + kRoomDepth;
  const std::vector<Span> rooms = partition(-half_x, half_x, rng);
  std::vector<double> corridor_doors, middle_doors;
  for (const Span& r : rooms) {
    corridor_doors.push_back(doorIn(r, rng));
    middle_doors.push_back(doorIn(r, rng));
    for (const double y : {corridor + kRoomDepth / 2, middle + kRoomDepth / 2})
      out.room_centres.emplace_back(r.mid(), sign * y, kProbeZ);
  }
  addWall(true, sign * corridor, {-half_x, half_x}, corridor_doors, out.boxes);
  addWall(true, sign * middle, {-half_x, half_x}, middle_doors, out.boxes);
  out.rooms += 2 * rooms.size();
  out.doors += 2 * rooms.size();

  // Partition walls between neighbouring rooms; two front and one back get a side door.
  std::vector<std::size_t> order(rooms.size() - 1);
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  shuffle(order, rng);
  for (std::size_t k = 0; k < order.size(); ++k) {
    const double x = rooms[order[k]].hi;
    Span front{corridor, middle}, rear{middle, back};
    if (sign < 0) front = {-middle, -corridor}, rear = {-back, -middle};
    const bool front_door = k < 2, rear_door = k == std::min<std::size_t>(2, order.size() - 1);
    addWall(false, x, front,
            front_door ? std::vector<double>{doorIn(front, rng)} : std::vector<double>{},
            out.boxes);
    addWall(false, x, rear,
            rear_door ? std::vector<double>{doorIn(rear, rng)} : std::vector<double>{}, out.boxes);
    out.doors += std::size_t(front_door) + std::size_t(rear_door);
  }
}

}  // namespace

Scene buildOffice(const SceneOptions& options) {
  SceneRng rng(options.seed);
  const double half_x = options.size / 2;
  const double half_y = kCorridorWidth / 2 + kWall / 2 + 2 * kRoomDepth;
  Layout layout;
  buildSide(+1, half_x, rng, layout);
  buildSide(-1, half_x, rng, layout);

  // Outer walls, inside the footprint so the cloud stays inside the bounds.
  std::vector<SolidBox>& boxes = layout.boxes;
  boxes.push_back({Vec3(-half_x, -half_y, 0), Vec3(half_x, -half_y + kWall, kHeight), kSideFaces});
  boxes.push_back({Vec3(-half_x, half_y - kWall, 0), Vec3(half_x, half_y, kHeight), kSideFaces});
  boxes.push_back({Vec3(-half_x, -half_y, 0), Vec3(-half_x + kWall, half_y, kHeight), kSideFaces});
  boxes.push_back({Vec3(half_x - kWall, -half_y, 0), Vec3(half_x, half_y, kHeight), kSideFaces});
  // Walls reaching the outer walls poke half a thickness past them: trim to the footprint.
  const Vec3 lo(-half_x, -half_y, 0), hi(half_x, half_y, kHeight);
  for (SolidBox& b : boxes) {
    b.min = b.min.cwiseMax(lo);
    b.max = b.max.cwiseMin(hi);
  }
  if (options.with_floor)
    boxes.push_back({Vec3(-half_x, -half_y, -0.2), Vec3(half_x, half_y, 0), kFaceZMax});
  boxes.push_back(
      {Vec3(-half_x, -half_y, kHeight), Vec3(half_x, half_y, kHeight + 0.2), kFaceZMin});

  Scene scene;
  sampleBoxUnion(boxes, options.point_spacing, scene.cloud);
  scene.bounds = {Vec3(-half_x, -half_y, 0), Vec3(half_x, half_y, kHeight)};
  scene.preset = "machine_hall";
  scene.probes = layout.room_centres;
  for (const double f : {-0.4, -0.2, 0.0, 0.2, 0.4})
    scene.probes.emplace_back(f * options.size, 0, kProbeZ);
  scene.start = Vec3(0, 0, kProbeZ);
  // Rooms and the corridor are the nodes, doors the edges of a connected graph.
  scene.loops = layout.doors - (layout.rooms + 1) + 1;
  scene.storey_floors = {0.0};
  return scene;
}

}  // namespace skelgraph::scenes_detail
