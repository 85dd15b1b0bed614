// Parameters: the table, presets, range checks, text parsing and parameter files.

#include "skelgraph/params.hpp"
#include "skelgraph/params_file.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>

namespace skelgraph {
namespace {

// The message of the exception `f` throws (fails the test if it throws none).
template <typename Exception, typename F>
std::string messageOf(F&& f) {
  try {
    f();
  } catch (const Exception& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an exception";
  return "";
}

// A fresh directory per test: ctest may run tests of this binary in parallel.
class ParamsFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("skelgraph_params_" +
            std::string(testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& content) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << content;
    return path;
  }

  std::filesystem::path dir_;
};

TEST(ParamTable, ListsEveryFieldInDeclarationOrder) {
  const std::vector<std::string> expected = {"resolution",
                                             "search_margin",
                                             "sampling_density",
                                             "max_ray_length",
                                             "max_expansion_ray_length",
                                             "min_node_radius",
                                             "frontier_creation_threshold",
                                             "frontier_jump_threshold",
                                             "frontier_split_threshold",
                                             "max_facets_grouped",
                                             "min_loop_creation_threshold",
                                             "min_flowback_creation_radius_threshold",
                                             "floor_check",
                                             "max_height_diff",
                                             "artificial_floor",
                                             "detect_scanned_floor",
                                             "open_plane_hit_fraction",
                                             "reseed_spacing",
                                             "loop_stretch",
                                             "inside_fraction",
                                             "max_nodes",
                                             "time_limit_s"};
  const auto& table = paramTable();
  ASSERT_EQ(table.size(), expected.size());
  for (std::size_t i = 0; i < table.size(); ++i) {
    EXPECT_EQ(table[i].name, expected[i]);
    EXPECT_FALSE(table[i].doc.empty()) << table[i].name;
    EXPECT_LE(table[i].min_value, table[i].max_value) << table[i].name;
  }
}

TEST(ParamTable, TypesUnitsAndRanges) {
  const auto info = [](const std::string& name) {
    for (const ParamInfo& p : paramTable()) {
      if (p.name == name) return p;
    }
    throw std::logic_error("no parameter " + name);
  };
  EXPECT_EQ(info("resolution").type, "float");
  EXPECT_EQ(info("resolution").unit, "m");
  EXPECT_EQ(formatRange(info("resolution")), "(0.005, 10] m");
  EXPECT_EQ(formatRange(info("search_margin")), "(0.01, 5] m");
  EXPECT_EQ(info("sampling_density").type, "int");
  EXPECT_EQ(formatRange(info("sampling_density")), "[20, 2000]");
  EXPECT_EQ(formatRange(info("frontier_jump_threshold")), "(1, 100]");
  EXPECT_EQ(formatRange(info("max_nodes")), "[1, 10000000]");
  EXPECT_EQ(info("floor_check").type, "bool");
  EXPECT_EQ(info("time_limit_s").unit, "s");
  EXPECT_EQ(formatRange(info("time_limit_s")), "[0, 1000000] s");
}

TEST(ParamTable, ParamValuesFollowTheTable) {
  SkeletonParams p;
  p.max_nodes = 7;
  p.floor_check = false;
  const auto values = paramValues(p);
  ASSERT_EQ(values.size(), paramTable().size());
  for (std::size_t i = 0; i < values.size(); ++i) EXPECT_EQ(values[i].first, paramTable()[i].name);
  EXPECT_EQ(std::get<double>(values[0].second), 0.2);
  EXPECT_EQ(std::get<int>(values[2].second), 100);
  EXPECT_EQ(std::get<bool>(values[12].second), false);
  EXPECT_EQ(std::get<double>(values[19].second), 0.7);  // inside_fraction
  EXPECT_EQ(std::get<int>(values[20].second), 7);

  const auto texts = paramValuesJson(p);
  ASSERT_EQ(texts.size(), values.size());
  EXPECT_EQ(texts[0], (std::pair<std::string, std::string>{"resolution", "0.2"}));
  EXPECT_EQ(texts[2].second, "100");
  EXPECT_EQ(texts[12].second, "false");
  EXPECT_EQ(texts[7].second, "3.0");  // floats stay floats
}

TEST(Presets, NamesAndDescriptions) {
  const std::vector<std::string> expected = {
      "maze", "machine_hall", "indoor_corridor", "multi_floor_hall", "cave", "outdoor"};
  EXPECT_EQ(presetNames(), expected);
  for (const std::string& name : presetNames()) {
    EXPECT_FALSE(presetDescription(name).empty()) << name;
    EXPECT_NO_THROW(preset(name).validate()) << name;
  }
}

TEST(Presets, UnknownNameListsValidOnes) {
  const std::string message = messageOf<std::invalid_argument>([] { preset("mazee"); });
  EXPECT_NE(message.find("'mazee'"), std::string::npos) << message;
  EXPECT_NE(message.find("maze, machine_hall, indoor_corridor"), std::string::npos) << message;
  EXPECT_THROW(presetDescription("nope"), std::invalid_argument);
}

// The fields every paper preset sets, in the order of the paper's table.
struct PaperRow {
  bool artificial_floor;
  double creation, jump, split;
  int loop;
  double flowback, node_radius, margin, ray, expansion_ray, height_diff;
  int density, facets;
  double resolution;
};

void expectPaperRow(const SkeletonParams& p, const PaperRow& r) {
  EXPECT_EQ(p.artificial_floor, r.artificial_floor);
  EXPECT_EQ(p.frontier_creation_threshold, r.creation);
  EXPECT_EQ(p.frontier_jump_threshold, r.jump);
  EXPECT_EQ(p.frontier_split_threshold, r.split);
  EXPECT_EQ(p.min_loop_creation_threshold, r.loop);
  EXPECT_EQ(p.min_flowback_creation_radius_threshold, r.flowback);
  EXPECT_EQ(p.min_node_radius, r.node_radius);
  EXPECT_EQ(p.search_margin, r.margin);
  EXPECT_EQ(p.max_ray_length, r.ray);
  EXPECT_EQ(p.max_expansion_ray_length, r.expansion_ray);
  EXPECT_EQ(p.max_height_diff, r.height_diff);
  EXPECT_EQ(p.sampling_density, r.density);
  EXPECT_EQ(p.max_facets_grouped, r.facets);
  EXPECT_EQ(p.resolution, r.resolution);
}

void expectUnlistedDefaults(const SkeletonParams& p) {
  const SkeletonParams d;
  EXPECT_EQ(p.detect_scanned_floor, d.detect_scanned_floor);
  EXPECT_EQ(p.max_nodes, d.max_nodes);
  EXPECT_EQ(p.time_limit_s, d.time_limit_s);
}

TEST(Presets, PaperValues) {
  SCOPED_TRACE("maze");
  expectPaperRow(preset("maze"),
                 {true, 1.0, 3.0, 3.0, 1, 0.3, 1.0, 0.25, 4.5, 5.0, 3.0, 100, 10, 0.2});
  EXPECT_TRUE(preset("maze").floor_check);
  expectUnlistedDefaults(preset("maze"));
  expectPaperRow(preset("machine_hall"),
                 {false, 1.0, 3.0, 3.0, 1, 0.75, 1.0, 0.2, 3.0, 5.0, 1.25, 100, 10, 0.2});
  expectUnlistedDefaults(preset("machine_hall"));
  expectPaperRow(preset("indoor_corridor"),
                 {false, 0.3, 3.0, 2.0, 1, 0.5, 0.5, 0.2, 2.0, 2.0, 1.5, 50, 10, 0.1});
  expectUnlistedDefaults(preset("indoor_corridor"));
  expectPaperRow(preset("multi_floor_hall"),
                 {false, 0.3, 2.0, 2.0, 1, 0.5, 1.0, 0.3, 5.0, 4.0, 2.5, 100, 10, 0.2});
  expectUnlistedDefaults(preset("multi_floor_hall"));
}

TEST(Presets, Variants) {
  const SkeletonParams cave = preset("cave");
  expectPaperRow(cave, {false, 1.0, 3.0, 3.0, 1, 0.3, 0.8, 0.2, 4.5, 5.0, 3.0, 100, 10, 0.2});
  EXPECT_FALSE(cave.floor_check);
  expectUnlistedDefaults(cave);

  const SkeletonParams outdoor = preset("outdoor");
  expectPaperRow(outdoor, {false, 1.0, 3.0, 3.0, 1, 0.3, 1.0, 0.25, 4.5, 5.0, 1.5, 100, 10, 0.2});
  EXPECT_TRUE(outdoor.floor_check);
  expectUnlistedDefaults(outdoor);
}

TEST(Validate, DefaultsAreValid) {
  EXPECT_NO_THROW(SkeletonParams().validate());
}

TEST(Validate, MessageNamesFieldValueAndRange) {
  SkeletonParams p;
  p.search_margin = -1;
  const std::string message = messageOf<std::invalid_argument>([&] { p.validate(); });
  EXPECT_EQ(message, "parameter 'search_margin' = -1 is out of range: allowed (0.01, 5] m");
}

TEST(Validate, NaNIsOutOfRange) {
  SkeletonParams p;
  p.resolution = std::numeric_limits<double>::quiet_NaN();
  const std::string message = messageOf<std::invalid_argument>([&] { p.validate(); });
  EXPECT_NE(message.find("'resolution'"), std::string::npos) << message;
  p.resolution = std::numeric_limits<double>::infinity();
  EXPECT_THROW(p.validate(), std::invalid_argument);
}

TEST(Validate, EveryNumericFieldRejectsValuesOutsideItsRange) {
  for (const ParamInfo& info : paramTable()) {
    if (info.type == "bool") continue;
    SCOPED_TRACE(info.name);
    // One past each end (or the end itself where it is excluded).
    const double below = info.min_inclusive ? info.min_value - 1 : info.min_value;
    const double above = info.max_inclusive ? info.max_value + 1 : info.max_value;
    for (const double bad : {below, above}) {
      SkeletonParams p;
      setParam(p, info.name,
               info.type == "int" ? std::to_string(std::llround(bad)) : std::to_string(bad));
      const std::string message = messageOf<std::invalid_argument>([&] { p.validate(); });
      EXPECT_NE(message.find("'" + info.name + "'"), std::string::npos) << message;
      EXPECT_NE(message.find(formatRange(info)), std::string::npos) << message;
    }
  }
}

TEST(Validate, RangeEndsAreHonoured) {
  SkeletonParams p;
  p.sampling_density = 20;
  p.frontier_split_threshold = 36;
  p.min_node_radius = 0;
  EXPECT_NO_THROW(p.validate());
  p.frontier_jump_threshold = 1;  // excluded end
  EXPECT_THROW(p.validate(), std::invalid_argument);
}

TEST(Validate, CrossFieldChecks) {
  SkeletonParams p;
  p.search_margin = 1.0;
  p.max_ray_length = 1.0;
  std::string message = messageOf<std::invalid_argument>([&] { p.validate(); });
  EXPECT_NE(message.find("'max_ray_length'"), std::string::npos) << message;
  EXPECT_NE(message.find("search_margin"), std::string::npos) << message;

  p.max_ray_length = 4.5;
  p.max_expansion_ray_length = 2.0;  // not > 2 x 1.0
  message = messageOf<std::invalid_argument>([&] { p.validate(); });
  EXPECT_NE(message.find("'max_expansion_ray_length'"), std::string::npos) << message;
  EXPECT_NE(message.find("2 x search_margin"), std::string::npos) << message;
  p.max_expansion_ray_length = 2.01;
  EXPECT_NO_THROW(p.validate());
}

TEST(SetParam, ParsesFloats) {
  SkeletonParams p;
  setParam(p, "search_margin", "0.3");
  EXPECT_EQ(p.search_margin, 0.3);
  setParam(p, "resolution", "1e-2");
  EXPECT_EQ(p.resolution, 0.01);
  setParam(p, "max_ray_length", " +4 ");
  EXPECT_EQ(p.max_ray_length, 4.0);
}

TEST(SetParam, ParsesInts) {
  SkeletonParams p;
  setParam(p, "sampling_density", "250");
  EXPECT_EQ(p.sampling_density, 250);
  for (const char* bad : {"1.5", "1e3", "12abc", "", "99999999999"}) {
    SCOPED_TRACE(bad);
    const std::string message =
        messageOf<std::invalid_argument>([&] { setParam(p, "sampling_density", bad); });
    EXPECT_NE(message.find("'sampling_density'"), std::string::npos) << message;
    EXPECT_NE(message.find("'" + std::string(bad) + "'"), std::string::npos) << message;
    EXPECT_NE(message.find("an int"), std::string::npos) << message;
  }
  EXPECT_EQ(p.sampling_density, 250);  // unchanged by the failures
}

TEST(SetParam, ParsesBools) {
  SkeletonParams p;
  for (const char* yes : {"true", "1", "yes", "on", "TRUE", "Yes"}) {
    p.floor_check = false;
    setParam(p, "floor_check", yes);
    EXPECT_TRUE(p.floor_check) << yes;
  }
  for (const char* no : {"false", "0", "no", "off", "Off"}) {
    p.floor_check = true;
    setParam(p, "floor_check", no);
    EXPECT_FALSE(p.floor_check) << no;
  }
  const std::string message =
      messageOf<std::invalid_argument>([&] { setParam(p, "floor_check", "maybe"); });
  EXPECT_NE(message.find("'maybe'"), std::string::npos) << message;
  EXPECT_NE(message.find("a bool"), std::string::npos) << message;
}

TEST(SetParam, RejectsBadFloats) {
  SkeletonParams p;
  const std::string message =
      messageOf<std::invalid_argument>([&] { setParam(p, "resolution", "0.2m"); });
  EXPECT_NE(message.find("'resolution'"), std::string::npos) << message;
  EXPECT_NE(message.find("'0.2m'"), std::string::npos) << message;
  EXPECT_NE(message.find("a float"), std::string::npos) << message;
}

TEST(SetParam, UnknownNameSuggestsNearest) {
  SkeletonParams p;
  EXPECT_EQ(messageOf<std::invalid_argument>([&] { setParam(p, "serch_margin", "0.3"); }),
            "unknown parameter 'serch_margin' (did you mean 'search_margin'?)");
  const std::string message =
      messageOf<std::invalid_argument>([&] { setParam(p, "colour", "red"); });
  EXPECT_NE(message.find("unknown parameter 'colour'"), std::string::npos) << message;
  EXPECT_EQ(message.find("did you mean"), std::string::npos) << message;
}

TEST(SetParam, NearestParamName) {
  EXPECT_EQ(nearestParamName("serch_margin"), "search_margin");
  EXPECT_EQ(nearestParamName("max-nodes"), "max_nodes");
  EXPECT_EQ(nearestParamName("Resolution"), "resolution");
  EXPECT_EQ(nearestParamName("frontier_jump_treshold"), "frontier_jump_threshold");
  EXPECT_EQ(nearestParamName("search_margin"), "search_margin");
  EXPECT_EQ(nearestParamName("zzz"), "");
  EXPECT_EQ(nearestParamName(""), "");
}

TEST(SetParam, ApplyOverride) {
  SkeletonParams p;
  applyOverride(p, "max_nodes=5");
  EXPECT_EQ(p.max_nodes, 5);
  applyOverride(p, " time_limit_s = 2.5");
  EXPECT_EQ(p.time_limit_s, 2.5);
  EXPECT_NE(
      messageOf<std::invalid_argument>([&] { applyOverride(p, "max_nodes"); }).find("key=value"),
      std::string::npos);
  EXPECT_THROW(applyOverride(p, "=5"), std::invalid_argument);
  EXPECT_THROW(applyOverride(p, "max_nodes="), std::invalid_argument);
}

TEST_F(ParamsFileTest, LoadsJsonWithPresetFirst) {
  // The preset is listed last but still applies first, so resolution survives.
  const std::string path = write("p.json", R"({"resolution": 0.1, "max_nodes": 50,
      "floor_check": false, "search_margin": "0.3", "preset": "machine_hall"})");
  SkeletonParams p;
  loadParamsFile(p, path);
  EXPECT_EQ(p.resolution, 0.1);
  EXPECT_EQ(p.max_nodes, 50);
  EXPECT_FALSE(p.floor_check);
  EXPECT_EQ(p.search_margin, 0.3);
  EXPECT_EQ(p.max_height_diff, 1.25);  // from the preset
  EXPECT_FALSE(p.artificial_floor);
}

TEST_F(ParamsFileTest, LoadsYaml) {
  const std::string path = write("p.yaml",
                                 "# comment\n"
                                 "preset: indoor_corridor\n"
                                 "sampling_density: 64\n"
                                 "detect_scanned_floor: no\n"
                                 "max_ray_length: \"2.5\"\n");
  SkeletonParams p;
  loadParamsFile(p, path);
  EXPECT_EQ(p.sampling_density, 64);
  EXPECT_FALSE(p.detect_scanned_floor);
  EXPECT_EQ(p.max_ray_length, 2.5);
  EXPECT_EQ(p.resolution, 0.1);  // from the preset

  SkeletonParams q;
  loadParamsFile(q, write("q.yml", "time_limit_s: 3\n"));
  EXPECT_EQ(q.time_limit_s, 3.0);
  EXPECT_EQ(q.resolution, SkeletonParams().resolution);
}

TEST_F(ParamsFileTest, EmptyYamlSetsNothing) {
  SkeletonParams p;
  p.max_nodes = 3;
  loadParamsFile(p, write("empty.yaml", ""));
  EXPECT_EQ(p.max_nodes, 3);
}

// Every error names the file first and says what is wrong; params stay untouched.
TEST_F(ParamsFileTest, Errors) {
  struct Case {
    const char* file;
    const char* content;
    const char* expected;
  };
  const Case cases[] = {
      {"syntax.json", "{\n  \"resolution\": 0.1,\n  oops\n}", "line 3"},
      {"syntax.yaml", "resolution: 0.1\nmax_nodes: [1, 2\n", "line"},
      {"overflow.json", R"({"resolution": 1e400})", "1e400"},
      {"unknown.json", R"({"serch_margin": 0.3})", "did you mean 'search_margin'?"},
      {"unknown.yaml", "serch_margin: 0.3\n", "did you mean 'search_margin'?"},
      {"type.json", R"({"max_nodes": 1.5})", "'max_nodes'"},
      {"type_bool.json", R"({"resolution": true})", "'resolution'"},
      {"type.yaml", "floor_check: maybe\n", "'floor_check'"},
      {"nested.json", R"({"resolution": {"value": 0.1}})", "nested object"},
      {"array.json", R"({"resolution": [0.1]})", "nested array"},
      {"null.json", R"({"resolution": null})", "null"},
      {"nested.yaml", "resolution:\n  value: 0.1\n", "nested"},
      {"empty_value.yaml", "resolution:\n", "empty value"},
      {"top.json", "[1, 2]", "object"},
      {"top.yaml", "- 1\n- 2\n", "map"},
      {"preset.json", R"({"preset": "mazee"})", "unknown preset 'mazee'"},
      {"ext.txt", "resolution: 0.1", "'.txt'"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const std::string path = write(c.file, c.content);
    SkeletonParams p;
    p.max_nodes = 3;
    const std::string message = messageOf<std::runtime_error>([&] { loadParamsFile(p, path); });
    EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
    EXPECT_EQ(p.max_nodes, 3);
  }
}

TEST_F(ParamsFileTest, MissingFile) {
  const std::string path = (dir_ / "missing.json").string();
  SkeletonParams p;
  const std::string message = messageOf<std::runtime_error>([&] { loadParamsFile(p, path); });
  EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
  EXPECT_NE(message.find("No such file"), std::string::npos) << message;
}

}  // namespace
}  // namespace skelgraph
