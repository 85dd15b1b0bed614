// Graph files besides JSON (PLY and OBJ line sets) and the node polyhedra mesh, read back
// with PCL's readers (what point-cloud tools use) and with a strict parse of our own.
// GraphML is read back with networkx in python/tests/test_formats.py.

#include "skelgraph/graph_formats.hpp"
#include "skelgraph/graph_io.hpp"
#include "skelgraph/pipeline.hpp"
#include "skelgraph/polyhedron_mesh.hpp"
#include "skelgraph/scenes.hpp"

#include <gtest/gtest.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/PolygonMesh.h>
#include <pcl/io/obj_io.h>
#include <pcl/io/ply_io.h>

#include <unistd.h>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace skelgraph {
namespace {

namespace fs = std::filesystem;

// A small maze built once: a real graph and its polyhedra.
const BuildResult& builtMaze() {
  static const BuildResult result = [] {
    SceneOptions options;
    options.size = 12;
    options.seed = 2;
    const Scene scene = generateScene("maze", options);
    PipelineOptions pipeline;
    pipeline.bounds = scene.bounds;
    pipeline.map_name = "maze & <12 m>";
    pipeline.build.keep_polyhedra = true;
    return buildFromCloud(scene.cloud, preset(scene.preset), pipeline);
  }();
  return result;
}

class FormatFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("skelgraph_formats_" +
            std::string(testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

std::vector<std::string> linesOf(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream s(line);
  std::vector<std::string> out;
  for (std::string w; s >> w;) out.push_back(w);
  return out;
}

// The value of field `name` of point `i` in a PCL blob, whatever its stored type.
double fieldValue(const pcl::PCLPointCloud2& cloud, const std::string& name, std::size_t i) {
  for (const pcl::PCLPointField& f : cloud.fields) {
    if (f.name != name) continue;
    const std::uint8_t* at = cloud.data.data() + i * cloud.point_step + f.offset;
    switch (f.datatype) {
      case pcl::PCLPointField::FLOAT32: {
        float v;
        std::memcpy(&v, at, sizeof v);
        return v;
      }
      case pcl::PCLPointField::FLOAT64: {
        double v;
        std::memcpy(&v, at, sizeof v);
        return v;
      }
      case pcl::PCLPointField::UINT8:
        return *at;
      default:
        throw std::runtime_error("unexpected datatype for field " + name);
    }
  }
  throw std::runtime_error("no field " + name);
}

TEST(GraphFormats, ChosenByNameOrExtension) {
  EXPECT_EQ(chooseGraphFormat("a/g.json"), GraphFormat::Json);
  EXPECT_EQ(chooseGraphFormat("g.GraphML"), GraphFormat::GraphMl);
  EXPECT_EQ(chooseGraphFormat("g.ply"), GraphFormat::Ply);
  EXPECT_EQ(chooseGraphFormat("g.obj"), GraphFormat::Obj);
  EXPECT_EQ(chooseGraphFormat("g.txt", "PLY"), GraphFormat::Ply);
  EXPECT_EQ(chooseGraphFormat("g.json", "obj"), GraphFormat::Obj);  // the name wins
  for (const char* bad : {"g.pcd", "graph", "g.json.bak"}) {
    try {
      chooseGraphFormat(bad);
      ADD_FAILURE() << bad;
    } catch (const std::invalid_argument& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(bad), std::string::npos) << m;
      EXPECT_NE(m.find("json, graphml, ply, obj"), std::string::npos) << m;
    }
  }
  EXPECT_THROW(chooseGraphFormat("g.json", "dot"), std::invalid_argument);
  EXPECT_EQ(chooseMeshFormat("p.PLY"), MeshFormat::Ply);
  EXPECT_EQ(chooseMeshFormat("p.obj"), MeshFormat::Obj);
  EXPECT_THROW(chooseMeshFormat("p.stl"), std::invalid_argument);
}

TEST_F(FormatFileTest, PlyLineSetReadsBackWithPclAndStrictly) {
  const SkeletonGraph& g = builtMaze().graph;
  ASSERT_GT(g.edges.size(), 5u);
  const std::string file = path("g.ply");
  saveGraphAs(g, file, chooseGraphFormat(file));

  pcl::PCLPointCloud2 cloud;
  ASSERT_EQ(pcl::io::loadPLYFile(file, cloud), 0);
  ASSERT_EQ(std::size_t(cloud.width) * cloud.height, g.vertices.size());
  for (std::size_t i = 0; i < g.vertices.size(); ++i) {
    const Vertex& v = g.vertices[i];
    EXPECT_EQ(fieldValue(cloud, "x", i), double(float(v.position.x()))) << i;
    EXPECT_EQ(fieldValue(cloud, "y", i), double(float(v.position.y()))) << i;
    EXPECT_EQ(fieldValue(cloud, "z", i), double(float(v.position.z()))) << i;
    EXPECT_EQ(fieldValue(cloud, "clearance", i), double(float(v.clearance))) << i;
    EXPECT_EQ(fieldValue(cloud, "kind", i), v.kind == VertexKind::Node ? 0.0 : 1.0) << i;
  }

  // PCL skips the edge element; read the whole file strictly.
  const std::vector<std::string> lines = linesOf(file);
  const std::vector<std::string> header = {"ply",
                                           "format ascii 1.0",
                                           lines.at(2),  // the comment
                                           "element vertex " + std::to_string(g.vertices.size()),
                                           "property float x",
                                           "property float y",
                                           "property float z",
                                           "property float clearance",
                                           "property uchar kind",
                                           "element edge " + std::to_string(g.edges.size()),
                                           "property int vertex1",
                                           "property int vertex2",
                                           "end_header"};
  ASSERT_EQ(lines.size(), header.size() + g.vertices.size() + g.edges.size());
  EXPECT_EQ(lines[2].rfind("comment ", 0), 0u);
  for (std::size_t i = 0; i < header.size(); ++i) EXPECT_EQ(lines[i], header[i]) << i;
  for (std::size_t i = 0; i < g.vertices.size(); ++i) {
    const auto w = words(lines[header.size() + i]);
    ASSERT_EQ(w.size(), 5u);
    EXPECT_EQ(std::stof(w[0]), float(g.vertices[i].position.x()));
  }
  for (std::size_t i = 0; i < g.edges.size(); ++i) {
    const auto w = words(lines[header.size() + g.vertices.size() + i]);
    ASSERT_EQ(w.size(), 2u);
    EXPECT_EQ(std::stoul(w[0]), g.edges[i].source);
    EXPECT_EQ(std::stoul(w[1]), g.edges[i].target);
  }
}

TEST_F(FormatFileTest, ObjLineSetReadsBackWithPclAndStrictly) {
  const SkeletonGraph& g = builtMaze().graph;
  const std::string file = path("g.obj");
  saveGraphAs(g, file, chooseGraphFormat(file));

  pcl::PCLPointCloud2 cloud;
  pcl::OBJReader reader;
  ASSERT_EQ(reader.read(file, cloud), 0);
  ASSERT_EQ(std::size_t(cloud.width) * cloud.height, g.vertices.size());
  for (std::size_t i = 0; i < g.vertices.size(); ++i) {
    for (int axis = 0; axis < 3; ++axis) {
      // PCL stores floats; the file holds the doubles exactly (checked below).
      EXPECT_EQ(fieldValue(cloud, std::string(1, char('x' + axis)), i),
                double(float(g.vertices[i].position[axis])))
          << i;
    }
  }

  std::size_t v = 0, l = 0;
  for (const std::string& line : linesOf(file)) {
    const auto w = words(line);
    ASSERT_FALSE(w.empty());
    if (w[0] == "#" || w[0][0] == '#' || w[0] == "o") continue;
    if (w[0] == "v") {
      ASSERT_EQ(w.size(), 4u) << line;
      ASSERT_LT(v, g.vertices.size());
      for (int axis = 0; axis < 3; ++axis) {
        EXPECT_EQ(std::stod(w[1 + axis]), g.vertices[v].position[axis]) << line;
      }
      ++v;
    } else if (w[0] == "l") {
      ASSERT_EQ(w.size(), 3u) << line;
      ASSERT_LT(l, g.edges.size());
      EXPECT_EQ(std::stoul(w[1]), g.edges[l].source + 1u) << line;
      EXPECT_EQ(std::stoul(w[2]), g.edges[l].target + 1u) << line;
      ++l;
    } else {
      ADD_FAILURE() << "unexpected record: " << line;
    }
  }
  EXPECT_EQ(v, g.vertices.size());
  EXPECT_EQ(l, g.edges.size());
}

// Expected mesh: polyhedra in ascending node id, vertices and triangles concatenated.
struct FlatMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::size_t, 3>> triangles;
  std::vector<std::uint32_t> triangle_node;
};

FlatMesh flatten(std::vector<NodePolyhedron> polyhedra) {
  std::stable_sort(polyhedra.begin(), polyhedra.end(),
                   [](const auto& a, const auto& b) { return a.vertex_id < b.vertex_id; });
  FlatMesh mesh;
  for (const NodePolyhedron& p : polyhedra) {
    const std::size_t offset = mesh.vertices.size();
    mesh.vertices.insert(mesh.vertices.end(), p.vertices.begin(), p.vertices.end());
    for (const auto& f : p.facets) {
      mesh.triangles.push_back({offset + f[0], offset + f[1], offset + f[2]});
      mesh.triangle_node.push_back(p.vertex_id);
    }
  }
  return mesh;
}

void expectMeshMatches(const pcl::PolygonMesh& read, const FlatMesh& mesh) {
  ASSERT_EQ(std::size_t(read.cloud.width) * read.cloud.height, mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_EQ(fieldValue(read.cloud, std::string(1, char('x' + axis)), i),
                double(float(mesh.vertices[i][axis])))
          << i;
    }
  }
  ASSERT_EQ(read.polygons.size(), mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    ASSERT_EQ(read.polygons[t].vertices.size(), 3u);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(read.polygons[t].vertices[k], mesh.triangles[t][k]);
  }
}

TEST_F(FormatFileTest, PolyhedraMeshReadsBackWithPcl) {
  const BuildResult& built = builtMaze();
  ASSERT_EQ(built.polyhedra.size(), built.graph.counts().nodes);
  const FlatMesh mesh = flatten(built.polyhedra);
  ASSERT_GT(mesh.triangles.size(), 10u);

  const std::string ply = path("p.ply");
  savePolyhedra(built.polyhedra, ply);
  pcl::PolygonMesh from_ply;
  ASSERT_GT(pcl::io::loadPLYFile(ply, from_ply), -1);
  expectMeshMatches(from_ply, mesh);

  const std::string obj = path("p.obj");
  savePolyhedra(built.polyhedra, obj);
  pcl::PolygonMesh from_obj;
  ASSERT_EQ(pcl::io::loadOBJFile(obj, from_obj), 0);
  expectMeshMatches(from_obj, mesh);

  // The node id of every face: PLY's face property, OBJ's groups; strictly parsed.
  const std::vector<std::string> lines = linesOf(ply);
  const auto end = std::find(lines.begin(), lines.end(), "end_header");
  ASSERT_NE(end, lines.end());
  const std::vector<std::string> header(lines.begin(), end);
  EXPECT_EQ(header, (std::vector<std::string>{
                        "ply", "format ascii 1.0", lines[2],
                        "element vertex " + std::to_string(mesh.vertices.size()),
                        "property float x", "property float y", "property float z",
                        "element face " + std::to_string(mesh.triangles.size()),
                        "property list uchar int vertex_indices", "property int node"}));
  const std::size_t first_face = header.size() + 1 + mesh.vertices.size();
  ASSERT_EQ(lines.size(), first_face + mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto w = words(lines[first_face + t]);
    ASSERT_EQ(w.size(), 5u);
    EXPECT_EQ(w[0], "3");
    EXPECT_EQ(std::stoul(w[4]), mesh.triangle_node[t]) << t;
  }
  std::vector<std::uint32_t> obj_face_node;
  std::size_t obj_vertices = 0;
  std::uint32_t group = 0;
  bool in_group = false;
  for (const std::string& line : linesOf(obj)) {
    const auto w = words(line);
    if (w.empty() || w[0][0] == '#') continue;
    if (w[0] == "g") {
      ASSERT_EQ(w.size(), 2u);
      ASSERT_EQ(w[1].rfind("node_", 0), 0u) << line;
      group = std::uint32_t(std::stoul(w[1].substr(5)));
      in_group = true;
    } else if (w[0] == "v") {
      ASSERT_EQ(w.size(), 4u);
      EXPECT_EQ(std::stod(w[1]), mesh.vertices[obj_vertices].x());
      ++obj_vertices;
    } else if (w[0] == "f") {
      ASSERT_EQ(w.size(), 4u);
      ASSERT_TRUE(in_group);
      obj_face_node.push_back(group);
    } else {
      ADD_FAILURE() << line;
    }
  }
  EXPECT_EQ(obj_vertices, mesh.vertices.size());
  EXPECT_EQ(obj_face_node, mesh.triangle_node);
}

TEST_F(FormatFileTest, WritersRefuseNonFiniteValuesAndLeaveNoFile) {
  SkeletonGraph g = builtMaze().graph;
  g.vertices[1].position.z() = std::numeric_limits<double>::infinity();
  for (const char* name : {"g.json", "g.graphml", "g.ply", "g.obj"}) {
    const std::string file = path(name);
    try {
      saveGraphAs(g, file, chooseGraphFormat(file));
      ADD_FAILURE() << name;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("vertex 1"), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST(GraphFormats, OutputIsDeterministic) {
  const SkeletonGraph& g = builtMaze().graph;
  for (GraphFormat f : graphFormats()) {
    EXPECT_EQ(graphToText(g, f, false), graphToText(SkeletonGraph(g), f, false)) << toString(f);
  }
  std::vector<NodePolyhedron> reversed(builtMaze().polyhedra.rbegin(),
                                       builtMaze().polyhedra.rend());
  EXPECT_EQ(polyhedraToObj(reversed), polyhedraToObj(builtMaze().polyhedra));
  EXPECT_EQ(polyhedraToPly(reversed), polyhedraToPly(builtMaze().polyhedra));
}

}  // namespace
}  // namespace skelgraph
