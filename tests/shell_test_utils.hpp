#pragma once
// Running commands and reading their output files, for the tests that drive the CLI.

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace skelgraph::testing {

/// The whole file as bytes ("" if it cannot be read).
inline std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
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

}  // namespace skelgraph::testing
