#pragma once
// A simulated exploration shared by the online tests: a 24 m maze, 8 scans of a 6 m sensor,
// generated once per test suite.

#include "skelgraph/scan_sequence.hpp"
#include "skelgraph/scenes.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace skelgraph::testing {

class MazeScansTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    SceneOptions scene_options;
    scene_options.size = 24;
    scene_ = new Scene(generateScene("maze", scene_options));
    ScanOptions scan_options;
    scan_options.scans = 8;
    scan_options.sensor_range = 6;
    scans_ = new std::vector<Scan>(simulateScans(*scene_, scan_options));
  }
  static void TearDownTestSuite() {
    delete scans_;
    delete scene_;
    scans_ = nullptr;
    scene_ = nullptr;
  }

  static inline Scene* scene_ = nullptr;
  static inline std::vector<Scan>* scans_ = nullptr;
};

}  // namespace skelgraph::testing
