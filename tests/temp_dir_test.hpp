#pragma once
// A test fixture with a fresh temporary directory per test (removed afterwards), and
// helpers to name and write files in it.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

namespace skelgraph::testing {

class TempDirTest : public ::testing::Test {
 protected:
  /// `prefix` names the directory: <tmp>/<prefix><pid>_<test name>.
  explicit TempDirTest(std::string prefix) : prefix_(std::move(prefix)) {}

  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           (prefix_ + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  static void write(const std::string& p, const std::string& bytes) {
    std::ofstream out(p, std::ios::binary);
    out.write(bytes.data(), std::streamsize(bytes.size()));
  }

  std::filesystem::path dir_;

 private:
  std::string prefix_;
};

}  // namespace skelgraph::testing
