// File-name helpers every layer shares (writeFileAtomically: test_graph.cpp).

#include "skelgraph/file_util.hpp"

#include <gtest/gtest.h>

namespace skelgraph {
namespace {

TEST(FileUtil, LowercaseExtension) {
  EXPECT_EQ(lowercaseExtension("maps/Office.PCD"), ".pcd");
  EXPECT_EQ(lowercaseExtension("graph.json"), ".json");
  EXPECT_EQ(lowercaseExtension("archive.tar.GZ"), ".gz");
  EXPECT_EQ(lowercaseExtension("no_extension"), "");
  EXPECT_EQ(lowercaseExtension("dir.d/file"), "");
}

TEST(FileUtil, ToLowerAsciiLeavesOtherBytesAlone) {
  EXPECT_EQ(toLowerAscii("GraphML"), "graphml");
  EXPECT_EQ(toLowerAscii("K\xc3\x84SE"), "k\xc3\x84se");  // UTF-8 bytes unchanged
  EXPECT_EQ(toLowerAscii(""), "");
}

}  // namespace
}  // namespace skelgraph
