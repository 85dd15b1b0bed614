// OctoMap files through liboctomap. Obstacles are points (the distance backends work on
// points), chosen so that distances from free space come out right without expanding the
// whole tree:
// - an occupied leaf contributes the centres of the finest voxels on its shell: a pruned
//   leaf of 2^k voxels a side is solid, and from outside it the nearest obstacle voxel is
//   always on its shell, so the interior would only cost memory;
// - with unknown space occupied, the unknown voxels that touch known free space (face
//   neighbours of free leaves that no leaf covers) become obstacles too. Unknown space is
//   bounded by exactly these voxels as seen from free space, so a distance query in free
//   space sees the same nearest obstacle as if every unknown voxel were filled, and the
//   unknown voxels far from free space (behind walls, outside the scanned box; all of them
//   lie within one voxel of the known box by construction) never have to be stored;
// - but a small pocket of unknown voxels that known ones enclose is a gap between the rays
//   that carved the free space (LoadOptions::unknown_gap_volume), and stays free: found by
//   a flood fill through the unknown voxels from each border voxel, stopped at the pocket
//   size (a larger region, or one that leaves the known box, is unobserved space).

#include "io/map_readers.hpp"

#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>
#include <octomap/OcTreeStamped.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace skelgraph::io_detail {

namespace {

using Key = octomap::OcTreeKey;

std::uint64_t packKey(const Key& k) {
  return (std::uint64_t(k[0]) << 32) | (std::uint64_t(k[1]) << 16) | std::uint64_t(k[2]);
}
Key unpackKey(std::uint64_t v) {
  return Key(octomap::key_type(v >> 32), octomap::key_type(v >> 16), octomap::key_type(v));
}

// The most voxels of side `voxel` a gap of `volume` m^3 holds (a pocket of exactly that
// volume included); capped far above any useful gap.
std::size_t gapVoxels(double volume, double voxel) {
  if (!(volume > 0) || !(voxel > 0)) return 0;
  return std::size_t(std::min(1e9, std::floor(volume / (voxel * voxel * voxel) + 1e-9)));
}

// Classifies unknown voxels into gaps (small enclosed pockets) and unobserved space.
template <class Tree>
class UnknownRegions {
 public:
  UnknownRegions(const Tree& tree, std::size_t max_gap_voxels)
      : tree_(tree), max_gap_(max_gap_voxels) {
    const unsigned depth = tree.getTreeDepth();
    bool any = false;
    for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
      const unsigned k = 1u << (depth - it.getDepth());
      const Key key = it.getKey();
      for (int a = 0; a < 3; ++a) {
        const unsigned lo = key[a] & ~(k - 1), hi = lo + k - 1;
        lo_[a] = any ? std::min(lo_[a], lo) : lo;
        hi_[a] = any ? std::max(hi_[a], hi) : hi;
      }
      any = true;
    }
  }

  /// Whether the unknown voxel `start` lies in a gap.
  bool inGap(std::uint64_t start) {
    if (max_gap_ == 0) return false;
    if (const auto it = known_.find(start); it != known_.end()) return it->second;
    // Breadth first: a region too large to be a gap is left as a ball of classified voxels
    // around its start, which the floods from the border voxels beside it meet at once.
    std::vector<std::uint64_t> region{start};
    std::unordered_set<std::uint64_t> in_region{start};
    bool gap = true;
    for (std::size_t head = 0; head < region.size() && gap; ++head) {
      const Key c = unpackKey(region[head]);
      for (int axis = 0; axis < 3 && gap; ++axis)
        for (int step = -1; step <= 1 && gap; step += 2) {
          const long v = long(c[axis]) + step;
          // Beyond the known box the unknown goes on: not a pocket.
          if (v < long(lo_[axis]) || v > long(hi_[axis])) {
            gap = false;
            break;
          }
          Key n = c;
          n[axis] = octomap::key_type(v);
          const std::uint64_t packed = packKey(n);
          if (in_region.count(packed) != 0 || tree_.search(n) != nullptr) continue;
          if (const auto it = known_.find(packed); it != known_.end()) {
            gap = it->second;  // a region met from elsewhere: unobserved (gaps are whole)
            break;
          }
          if (region.size() >= max_gap_) {
            gap = false;
            break;
          }
          in_region.insert(packed);
          region.push_back(packed);
        }
    }
    for (const std::uint64_t v : region) known_[v] = gap;
    return gap;
  }

 private:
  const Tree& tree_;
  std::size_t max_gap_;
  std::array<unsigned, 3> lo_{}, hi_{};
  std::unordered_map<std::uint64_t, bool> known_;
};

template <class Tree>
PointCloud octreeObstacles(const Tree& tree, const LoadOptions& options, LoadReport& report) {
  const unsigned max_depth = tree.getTreeDepth();
  report.octree_resolution = tree.getResolution();
  // Pass 1: counts, so that a huge tree fails before the points are allocated. The unknown
  // border is bounded by the number of probes (one per face voxel of a free leaf).
  std::size_t shell_voxels = 0, probes = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const std::size_t k = std::size_t(1) << (max_depth - it.getDepth());
    if (tree.isNodeOccupied(*it)) {
      ++report.occupied_leaves;
      const std::size_t inner = k > 2 ? k - 2 : 0;
      shell_voxels += k * k * k - inner * inner * inner;
    } else {
      ++report.free_leaves;
      if (options.unknown == UnknownSpace::Occupied) probes += 6 * k * k;
    }
  }
  checkMemoryLimit("expanding the octree's occupied leaves and unknown border",
                   (shell_voxels + probes) * sizeof(Vec3f) + probes * sizeof(std::uint64_t),
                   options.memory_limit_bytes);
  PointCloud cloud;
  cloud.points.reserve(shell_voxels);
  std::vector<std::uint64_t> unknown;
  unknown.reserve(probes);
  const auto add = [&](const Key& key) {
    const octomap::point3d c = tree.keyToCoord(key);
    cloud.points.emplace_back(c.x(), c.y(), c.z());
  };
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const unsigned k = 1u << (max_depth - it.getDepth());
    // The leaf's key is its centre; its voxels are the k^3 keys from the aligned base.
    Key base = it.getKey();
    for (int a = 0; a < 3; ++a) base[a] = octomap::key_type(base[a] & ~(k - 1));
    if (tree.isNodeOccupied(*it)) {
      for (unsigned i = 0; i < k; ++i)
        for (unsigned j = 0; j < k; ++j)
          for (unsigned l = 0; l < k; ++l) {
            const bool on_shell =
                i == 0 || j == 0 || l == 0 || i + 1 == k || j + 1 == k || l + 1 == k;
            if (on_shell)
              add(Key(octomap::key_type(base[0] + i), octomap::key_type(base[1] + j),
                      octomap::key_type(base[2] + l)));
          }
      continue;
    }
    if (options.unknown != UnknownSpace::Occupied) continue;
    // Face neighbours of a free leaf, just outside it on each of the six sides.
    for (int axis = 0; axis < 3; ++axis) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (int side = 0; side < 2; ++side) {
        const long outside = side == 0 ? long(base[axis]) - 1 : long(base[axis]) + long(k);
        if (outside < 0 || outside > 0xFFFF) continue;
        for (unsigned i = 0; i < k; ++i)
          for (unsigned j = 0; j < k; ++j) {
            Key n;
            n[axis] = octomap::key_type(outside);
            n[u] = octomap::key_type(base[u] + i);
            n[v] = octomap::key_type(base[v] + j);
            if (tree.search(n) == nullptr) unknown.push_back(packKey(n));
          }
      }
    }
  }
  std::sort(unknown.begin(), unknown.end());
  unknown.erase(std::unique(unknown.begin(), unknown.end()), unknown.end());
  const double voxel = tree.getResolution();
  UnknownRegions<Tree> regions(tree, gapVoxels(options.unknown_gap_volume, voxel));
  const auto gap_end = std::remove_if(unknown.begin(), unknown.end(),
                                      [&](std::uint64_t v) { return regions.inGap(v); });
  report.unknown_gap_voxels = std::size_t(unknown.end() - gap_end);
  unknown.erase(gap_end, unknown.end());
  report.unknown_border_voxels = unknown.size();
  for (std::uint64_t packed : unknown) add(unpackKey(packed));
  report.points_read = report.occupied_leaves + report.free_leaves;
  if (cloud.empty())
    throw std::runtime_error("the octree has no occupied voxels" +
                             std::string(options.unknown == UnknownSpace::Free
                                             ? ""
                                             : " and no unknown space next to free space"));
  return cloud;
}

void expectFirstLine(std::istream& in, const std::string& expected, const std::string& what) {
  std::string first;
  std::getline(in, first);
  if (!first.empty() && first.back() == '\r') first.pop_back();
  if (first.rfind(expected, 0) != 0)
    throw std::runtime_error("not an OctoMap " + what + " file (first line is not '" + expected +
                             "')");
  in.seekg(0);
}

// liboctomap's readers recurse once per inner node and do not stop at the end of the
// stream: a corrupt or truncated tree recursed until the stack overflowed (found by
// fuzz/fuzz_octomap_bt). So the tree data is walked here first, without recursion: it must
// end where the file ends (no node cut short), and no node may lie deeper than an OctoMap's
// 16 levels. `header` is everything up to and including the "data" line.
struct TreeHeader {
  std::string id;
  std::size_t size = 0;  ///< nodes; 0: an empty tree, no data follows
  double resolution = 0;
  std::size_t data_offset = 0;
};

// The header's values are read as liboctomap reads them (a stream's >>).
template <typename Value>
Value headerValue(const std::string& text, const char* what) {
  std::istringstream in(text);
  Value value{};
  if (!(in >> value))
    throw std::runtime_error(std::string("corrupt OctoMap header (") + what + " '" + text + "')");
  return value;
}

TreeHeader readTreeHeader(const std::string& bytes) {
  TreeHeader h;
  std::size_t pos = 0;
  while (pos < bytes.size()) {
    const std::size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) break;
    std::string line = bytes.substr(pos, end - pos);
    pos = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.rfind("id ", 0) == 0) h.id = line.substr(3);
    if (line.rfind("size ", 0) == 0) h.size = headerValue<unsigned>(line.substr(5), "size");
    if (line.rfind("res ", 0) == 0) h.resolution = headerValue<double>(line.substr(4), "res");
    if (line == "data") {
      if (h.id.empty()) throw std::runtime_error("corrupt OctoMap header (no id)");
      if (h.id == "1") h.id = "OcTree";  // the id of old files, as liboctomap renames it
      if (!(h.resolution > 0)) throw std::runtime_error("corrupt OctoMap header (no positive res)");
      h.data_offset = pos;
      return h;
    }
  }
  throw std::runtime_error("corrupt OctoMap header (no 'data' line)");
}

// Walks the tree data from `offset`: each node is `node_bytes` of payload and a child mask
// (1 byte, .ot) or two bytes of 2-bit child codes (.bt, code 3 = inner child).
void checkTreeData(const std::string& bytes, std::size_t offset, bool binary,
                   std::size_t node_bytes) {
  constexpr int kMaxDepth = 16;
  std::vector<int> pending{0};  // depths of nodes still to read
  std::size_t pos = offset;
  while (!pending.empty()) {
    const int depth = pending.back();
    pending.pop_back();
    const std::size_t need = binary ? 2 : node_bytes + 1;
    if (pos + need > bytes.size())
      throw std::runtime_error("corrupt OctoMap data (the tree is cut short)");
    int children = 0;
    if (binary) {
      for (int b = 0; b < 2; ++b) {
        const auto mask = static_cast<unsigned char>(bytes[pos + std::size_t(b)]);
        for (int i = 0; i < 4; ++i) children += ((mask >> (2 * i)) & 3u) == 3u ? 1 : 0;
      }
    } else {
      const auto mask = static_cast<unsigned char>(bytes[pos + node_bytes]);
      for (int i = 0; i < 8; ++i) children += (mask >> i) & 1u;
    }
    pos += need;
    if (children > 0 && depth + 1 > kMaxDepth)
      throw std::runtime_error("corrupt OctoMap data (nodes deeper than 16 levels)");
    pending.insert(pending.end(), std::size_t(children), depth + 1);
  }
}

// Reads the header and checks the tree data that follows it (see checkTreeData).
TreeHeader validateTree(std::istream& in, bool binary) {
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.clear();
  const TreeHeader h = readTreeHeader(bytes);
  std::size_t node_bytes = 4;  // OcTree: a float log-odds value
  if (h.id == "ColorOcTree") node_bytes = 4 + 3;
  if (h.id == "OcTreeStamped") node_bytes = 4 + 4;
  if (h.size != 0) checkTreeData(bytes, h.data_offset, binary, node_bytes);
  return h;
}

// The tree is read from its data with liboctomap's node readers, after our own header parse
// and validation: its file readers (readBinary, AbstractOcTree::read) would parse the header
// again and print to std::cerr about what they find, and the library never prints. On a new
// tree and a good stream the node readers print nothing. The tree is made as liboctomap makes
// it (the type's default resolution, then the file's).
template <class Tree, class Use>
auto readTreeData(std::istream& in, const TreeHeader& h, bool binary, Use&& use) {
  Tree tree(0.1);
  tree.setResolution(h.resolution);
  in.seekg(std::streamoff(h.data_offset));
  if (!in) throw std::runtime_error("cannot read the OctoMap data");
  if (h.size != 0) {
    if (binary) {
      tree.readBinaryData(in);
    } else {
      tree.readData(in);
    }
  }
  // A binary tree stores no payload bytes, so its node count is the one check left.
  if (binary && tree.size() != h.size) throw std::runtime_error("corrupt OctoMap binary data");
  return use(tree);
}

// The free leaves as boxes, the occupied ones as octreeObstacles gives them with unknown
// space free (a growing map's unknown space shrinks: the observed space says where it is).
template <class Tree>
OctomapObservation octreeObservation(const Tree& tree, const LoadOptions& options,
                                     LoadReport& report) {
  LoadOptions occupied_only = options;
  occupied_only.unknown = UnknownSpace::Free;
  OctomapObservation out;
  out.occupied = octreeObstacles(tree, occupied_only, report);
  out.resolution = tree.getResolution();
  checkMemoryLimit("the octree's free leaves as boxes", report.free_leaves * sizeof(Aabb),
                   options.memory_limit_bytes);
  out.free.reserve(report.free_leaves);
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (tree.isNodeOccupied(*it)) continue;
    const double half = 0.5 * it.getSize();
    const Vec3 c(it.getX(), it.getY(), it.getZ());
    out.free.push_back(Aabb{c - Vec3::Constant(half), c + Vec3::Constant(half)});
  }
  return out;
}

// Calls use(tree) on the file's tree, of the type its header names.
template <class Use>
auto withOctomap(const std::string& path, LoadReport& report, Use&& use) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open for reading");
  const bool binary = path.size() >= 3 && (path.substr(path.size() - 3) == ".bt" ||
                                           path.substr(path.size() - 3) == ".BT");
  if (binary) {
    report.format = "octomap-bt";
    expectFirstLine(in, "# Octomap OcTree binary file", ".bt");
    // Binary files hold occupancy only, whatever their id says: read as an OcTree.
    return readTreeData<octomap::OcTree>(in, validateTree(in, true), true, use);
  }
  report.format = "octomap-ot";
  expectFirstLine(in, "# Octomap OcTree file", ".ot");
  const TreeHeader h = validateTree(in, false);
  if (h.id == "OcTree") return readTreeData<octomap::OcTree>(in, h, false, use);
  if (h.id == "ColorOcTree") return readTreeData<octomap::ColorOcTree>(in, h, false, use);
  if (h.id == "OcTreeStamped") return readTreeData<octomap::OcTreeStamped>(in, h, false, use);
  throw std::runtime_error("octree type '" + h.id +
                           "' holds no occupancy we read (expected OcTree, ColorOcTree or "
                           "OcTreeStamped)");
}

}  // namespace

PointCloud readOctomap(const std::string& path, const LoadOptions& options, LoadReport& report) {
  return withOctomap(path, report,
                     [&](const auto& tree) { return octreeObstacles(tree, options, report); });
}

OctomapObservation readOctomapObservation(const std::string& path, const LoadOptions& options,
                                          LoadReport& report) {
  return withOctomap(path, report,
                     [&](const auto& tree) { return octreeObservation(tree, options, report); });
}

}  // namespace skelgraph::io_detail
