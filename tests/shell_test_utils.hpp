#pragma once
// Running commands and reading their output files, for the tests that drive the CLI.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace skelgraph::testing {

/// The whole file as bytes ("" if it cannot be read).
inline std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// The lines of `text` that hold more than blanks.
inline std::vector<std::string> nonEmptyLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.find_first_not_of(" \t\r") != std::string::npos) lines.push_back(line);
  return lines;
}

/// `s` as one single-quoted POSIX shell word.
inline std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// Exit status of a std::system result; -1 if the process did not exit normally.
inline int exitStatus(int raw) {
  return (raw != -1 && WIFEXITED(raw)) ? WEXITSTATUS(raw) : -1;
}

/// Runs a shell command line with stdout and stderr into `log`, no stdin; its exit status.
inline int runShell(const std::string& command, const std::filesystem::path& log) {
  return exitStatus(
      std::system((command + " >" + shellQuote(log.string()) + " 2>&1 </dev/null").c_str()));
}

/// One run of the command-line tool.
struct CliRun {
  int status = -1;  ///< exit status (WEXITSTATUS), -1 if the process did not exit normally
  std::string out;
  std::string err;
  std::string command;
};

inline std::ostream& operator<<(std::ostream& os, const CliRun& r) {
  return os << "command: " << r.command << "\nexit status: " << r.status << "\nstdout:\n"
            << r.out << "\nstderr:\n"
            << r.err;
}

/// Runs `cli` with `args` (no stdin), its stdout and stderr kept in numbered files under
/// `logs`; under `timeout` when timeout_seconds > 0.
inline CliRun runCliLogged(const std::string& cli, const std::vector<std::string>& args,
                           const std::filesystem::path& logs, int timeout_seconds = 0) {
  static int counter = 0;
  ++counter;
  const std::filesystem::path out = logs / (std::to_string(counter) + ".out");
  const std::filesystem::path err = logs / (std::to_string(counter) + ".err");
  CliRun r;
  r.command = (timeout_seconds > 0 ? "timeout " + std::to_string(timeout_seconds) + " " : "") +
              shellQuote(cli);
  for (const auto& a : args) r.command += " " + shellQuote(a);
  const std::string line = r.command + " >" + shellQuote(out.string()) + " 2>" +
                           shellQuote(err.string()) + " </dev/null";
  r.status = exitStatus(std::system(line.c_str()));
  r.out = readFile(out);
  r.err = readFile(err);
  return r;
}

/// A fresh, empty directory root/out_<name of the running test>.
inline std::filesystem::path freshTestDirectory(const std::filesystem::path& root) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = root / (std::string("out_") + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace skelgraph::testing
