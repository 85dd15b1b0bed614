// loadPointCloud: checks the file, reads its header ourselves, lets PCL decode the body and
// converts the result. Every failure becomes one std::runtime_error "<path>: <problem>".

#include "io/cloud2_to_points.hpp"
#include "io/map_readers.hpp"
#include "io/pcd_header.hpp"
#include "io/ply_header.hpp"
#include "io/quiet_pcl.hpp"
#include "io/triangle_mesh.hpp"
#include "skelgraph/file_util.hpp"
#include "skelgraph/io.hpp"

#include <fcntl.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace skelgraph {

namespace {

namespace fs = std::filesystem;
using namespace io_detail;

void checkFile(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) throw std::runtime_error("file not found");
  if (fs::is_directory(st)) throw std::runtime_error("is a directory, not a point-cloud file");
  if (!fs::is_regular_file(st)) throw std::runtime_error("not a regular file");
  if (fs::file_size(path) == 0) throw std::runtime_error("empty file (0 bytes)");
}

// A file mapped read-only into memory (what PCL's own reader does), unmapped on destruction.
class MappedFile {
 public:
  explicit MappedFile(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0) throw std::runtime_error("cannot open the file for reading");
    size_ = fs::file_size(path);
    void* map = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
    ::close(fd);
    if (map == MAP_FAILED) throw std::runtime_error("cannot map the file into memory");
    data_ = static_cast<const unsigned char*>(map);
  }
  ~MappedFile() { ::munmap(const_cast<unsigned char*>(data_), size_); }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  const unsigned char* data() const { return data_; }

 private:
  const unsigned char* data_ = nullptr;
  std::size_t size_ = 0;
};

// The x, y and z fields of a binary PCD when they are plain float32/float64 scalars (nullopt
// otherwise: PCL's decoding and cloud2ToPoints then say what is wrong).
std::optional<std::array<CoordField, 3>> plainCoordinates(const PcdHeader& header) {
  std::array<CoordField, 3> coords;
  std::array<bool, 3> found{};
  std::size_t offset = 0;
  for (const PcdField& f : header.fields) {
    for (int axis = 0; axis < 3; ++axis) {
      if (f.name != std::string(1, char('x' + axis))) continue;
      if (found[axis] || f.type != 'F' || f.count != 1 || (f.size != 4 && f.size != 8))
        return std::nullopt;
      found[axis] = true;
      coords[axis] = {offset, f.size == 8};
    }
    offset += f.size * f.count;
  }
  if (!found[0] || !found[1] || !found[2]) return std::nullopt;
  return coords;
}

PointCloud readBinaryPcd(const std::string& path, const PcdHeader& header,
                         const std::array<CoordField, 3>& coords, LoadReport& report) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open the file for reading");
  in.seekg(std::streamoff(header.data_offset));
  const std::size_t step = header.pointBytes();
  // About 12 MB a chunk, however wide a point's record is.
  const std::size_t chunk_points =
      std::min(header.points, std::max<std::size_t>(1, (std::size_t{12} << 20) / step));
  // Not zero-filled: every byte used is read first.
  const std::unique_ptr<std::uint8_t[]> chunk(new std::uint8_t[chunk_points * step]);
  report.points_read = header.points;
  report.points_skipped = 0;
  PointCloud cloud;
  cloud.points.reserve(header.points);
  for (std::size_t first = 0; first < header.points; first += chunk_points) {
    const std::size_t count = std::min(chunk_points, header.points - first);
    if (!in.read(reinterpret_cast<char*>(chunk.get()), std::streamsize(count * step)))
      throw std::runtime_error("corrupt data (the binary body ends early)");
    appendRecords(chunk.get(), 1, count, 0, step, coords, first, cloud, report);
  }
  if (cloud.empty()) throw noFinitePoints(header.points);
  return cloud;
}

PointCloud loadPcd(const std::string& path, LoadReport& report) {
  const PcdHeader header = readPcdHeader(path);
  report.format = "pcd-" + header.encoding;
  if (header.points == 0) throw std::runtime_error("zero points (header says POINTS 0)");
  checkPcdBody(header, path);
  pcl::PCLPointCloud2 blob;
  const auto corrupt = [&] {
    return std::runtime_error("corrupt data (PCL could not decode the " + header.encoding +
                              " body)");
  };
  if (header.encoding == "ascii") {
    if (pcl::PCDReader().read(path, blob) < 0) throw corrupt();
    return cloud2ToPoints(blob, header.points, report);
  }
  // PCL 1.13's readHeader(file) goes on reading "lines" after the DATA line through the whole
  // binary body (65 ms of the 90 ms load of a 1.09 M point maze), so PCL parses the header
  // text alone here and then decodes the body from the mapped file, as its read() would.
  // A binary body of plain float coordinates is read in chunks and decoded as it comes: no
  // copy of the whole body is held, as PCL's blob (and a mapped file's pages) would be.
  if (header.encoding == "binary") {
    if (const auto coords = plainCoordinates(header))
      return readBinaryPcd(path, header, *coords, report);
  }
  const MappedFile file(path);
  const unsigned char* bytes = file.data();
  std::istringstream head(std::string(bytes, bytes + header.data_offset));
  pcl::PCDReader reader;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned int data_index = 0;
  if (reader.readHeader(head, blob, origin, orientation, version, data_type, data_index) < 0 ||
      data_type == 0 ||
      reader.readBodyBinary(bytes, blob, version, data_type == 2, unsigned(header.data_offset)) <
          0) {
    throw corrupt();
  }
  return cloud2ToPoints(blob, header.points, report);
}

// Meshes are accepted: their vertices are loaded as points and the faces ignored. Sampling
// the faces (for coarse meshes whose vertices are far apart) is not done yet.
PointCloud loadPly(const std::string& path, LoadReport& report) {
  const PlyHeader header = readPlyHeader(path);
  report.format = "ply";
  const PlyElement* vertex = header.vertex();
  if (!vertex) throw std::runtime_error("no vertex element, so no x/y/z fields");
  for (const char* axis : {"x", "y", "z"}) {
    const auto p = std::find_if(vertex->properties.begin(), vertex->properties.end(),
                                [&](const PlyProperty& q) { return q.name == axis; });
    if (p == vertex->properties.end())
      throw std::runtime_error(std::string("no x/y/z fields (vertex has no property ") + axis +
                               ")");
    if (!p->count_type.empty() || (p->type != "float32" && p->type != "float64"))
      throw std::runtime_error(std::string("field ") + axis + " is " +
                               (p->count_type.empty() ? p->type : "a list") +
                               "; x/y/z must be float32 or float64");
  }
  if (vertex->count == 0) throw std::runtime_error("zero points (element vertex 0)");
  checkPlyBody(header, path);
  pcl::PCLPointCloud2 blob;
  if (pcl::PLYReader().read(path, blob) < 0)
    throw std::runtime_error("corrupt data (PCL could not decode the " + header.format + " body)");
  return cloud2ToPoints(blob, vertex->count, report);
}

PointCloud loadMeshFile(const std::string& path, const std::string& ext, const LoadOptions& options,
                        LoadReport& report) {
  TriangleMesh mesh;
  if (ext == ".stl") {
    mesh = readStl(path, report.format);
  } else if (ext == ".obj") {
    report.format = "obj";
    mesh = readObj(path);
  } else {
    report.format = "ply-mesh";
    mesh = readPlyMesh(path);
  }
  report.points_read = mesh.vertices.size();
  return sampleMeshSurface(mesh, options.resolution, options.memory_limit_bytes, report);
}

}  // namespace

UnknownSpace parseUnknownSpace(const std::string& text) {
  if (text == "occupied") return UnknownSpace::Occupied;
  if (text == "free") return UnknownSpace::Free;
  throw std::invalid_argument("unknown space must be occupied or free, got '" + text + "'");
}

namespace {

// Runs load(report) on an existing file: the report starts empty, and an error names the file
// (a memory limit's names what needed the memory already: the CLI adds nothing).
template <class Load>
auto loadNamingTheFile(const std::string& path, LoadReport* report, Load&& load) {
  LoadReport local;
  LoadReport& r = report ? *report : local;
  r = LoadReport{};
  try {
    checkFile(path);
    return load(r);
  } catch (const MemoryLimitError&) {
    throw;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace

PointCloud loadMap(const std::string& path, const LoadOptions& options, LoadReport* report) {
  const QuietPcl quiet;
  const std::string ext = lowercaseExtension(path);
  return loadNamingTheFile(path, report, [&](LoadReport& r) {
    if (ext == ".pcd") return loadPcd(path, r);
    if (ext == ".ply") {
      // A PLY with faces is a mesh: its vertices alone would leave holes between them.
      if (readPlyHeader(path).faces() > 0) return loadMeshFile(path, ext, options, r);
      return loadPly(path, r);
    }
    if (ext == ".obj" || ext == ".stl") return loadMeshFile(path, ext, options, r);
    if (ext == ".xyz" || ext == ".txt") return readXyz(path, r);
    if (ext == ".bt" || ext == ".ot") return readOctomap(path, options, r);
    throw std::runtime_error("unsupported extension '" + ext +
                             "' (expected .pcd, .ply, .obj, .stl, .xyz, .txt, .bt or .ot)");
  });
}

OctomapObservation loadOctomapObservation(const std::string& path, const LoadOptions& options,
                                          LoadReport* report) {
  const std::string ext = lowercaseExtension(path);
  return loadNamingTheFile(path, report, [&](LoadReport& r) {
    if (ext != ".bt" && ext != ".ot")
      throw std::runtime_error("not an OctoMap: expected .bt or .ot, got '" + ext + "'");
    return readOctomapObservation(path, options, r);
  });
}

PointCloud loadPointCloud(const std::string& path, LoadReport* report) {
  const QuietPcl quiet;
  LoadReport local;
  LoadReport& r = report ? *report : local;
  r = LoadReport{};
  try {
    checkFile(path);
    const std::string ext = lowercaseExtension(path);
    if (ext == ".pcd") return loadPcd(path, r);
    if (ext == ".ply") return loadPly(path, r);
    throw std::runtime_error("unsupported extension '" + ext + "' (expected .pcd or .ply)");
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace skelgraph
