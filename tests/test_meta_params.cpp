// Reading a graph's recorded parameters back: every type, unknown names, old graphs.

#include "skelgraph/meta_params.hpp"

#include <gtest/gtest.h>

#include <string>

namespace skelgraph {
namespace {

TEST(MetaParams, ReadsBackWhatTheBuildRecorded) {
  const SkeletonParams built = preset("machine_hall");
  const MetaParams read = paramsFromMeta(paramValuesJson(built));
  EXPECT_TRUE(read.ignored.empty());
  EXPECT_EQ(paramValuesJson(read.params), paramValuesJson(built));
}

TEST(MetaParams, BoolsIntsAndFloatsAllParse) {
  const MetaParams read = paramsFromMeta({{"floor_check", "false"},
                                          {"max_nodes", "12"},
                                          {"resolution", "0.1"},
                                          {"loop_stretch", "2"}});
  EXPECT_TRUE(read.ignored.empty());
  EXPECT_FALSE(read.params.floor_check);
  EXPECT_EQ(read.params.max_nodes, 12);
  EXPECT_DOUBLE_EQ(read.params.resolution, 0.1);
  EXPECT_DOUBLE_EQ(read.params.loop_stretch, 2.0);
}

TEST(MetaParams, UnknownAndMalformedEntriesAreReported) {
  const MetaParams read =
      paramsFromMeta({{"from_the_future", "1"}, {"resolution", "\"fine\""}, {"max_nodes", "7"}});
  ASSERT_EQ(read.ignored.size(), 2u);
  EXPECT_NE(read.ignored[0].find("from_the_future"), std::string::npos) << read.ignored[0];
  EXPECT_NE(read.ignored[1].find("resolution"), std::string::npos) << read.ignored[1];
  EXPECT_EQ(read.params.max_nodes, 7);
  EXPECT_DOUBLE_EQ(read.params.resolution, SkeletonParams{}.resolution);
}

TEST(MetaParams, AGraphWithoutInsideFractionHadTheRestrictionOff) {
  EXPECT_EQ(paramsFromMeta({}).params.inside_fraction, 0);
  EXPECT_DOUBLE_EQ(paramsFromMeta({{"inside_fraction", "0.5"}}).params.inside_fraction, 0.5);
}

TEST(MetaParams, AnOutOfRangeSetFallsBackToTheDefaults) {
  const MetaParams read = paramsFromMeta({{"resolution", "-1"}, {"max_nodes", "7"}});
  ASSERT_EQ(read.ignored.size(), 1u);
  EXPECT_NE(read.ignored[0].find("resolution"), std::string::npos) << read.ignored[0];
  EXPECT_EQ(paramValuesJson(read.params), paramValuesJson(SkeletonParams{}));
}

TEST(MetaParams, OneValueByName) {
  const RecordedParams recorded = {
      {"artificial_floor", "true"}, {"floor_check", "false"}, {"search_margin", "0.3"}};
  EXPECT_EQ(metaParam(recorded, "artificial_floor"), 1.0);
  EXPECT_EQ(metaParam(recorded, "floor_check"), 0.0);
  EXPECT_EQ(metaParam(recorded, "search_margin"), 0.3);
  EXPECT_FALSE(metaParam(recorded, "resolution").has_value());  // not recorded
  EXPECT_FALSE(metaParam(recorded, "no_such_name").has_value());
  EXPECT_FALSE(metaParam({{"resolution", "fine"}}, "resolution").has_value());
}

}  // namespace
}  // namespace skelgraph
