// File names and atomic writes (see skelgraph/file_util.hpp).

#include "skelgraph/file_util.hpp"

#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace skelgraph {
namespace {

std::string errnoText() {
  return std::strerror(errno);
}

[[noreturn]] void failWrite(const std::string& path, const std::string& reason) {
  throw std::runtime_error("cannot write '" + path + "': " + reason);
}

}  // namespace

std::string toLowerAscii(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string lowercaseExtension(const std::string& path) {
  return toLowerAscii(std::filesystem::path(path).extension().string());
}

void writeFileAtomically(const std::string& path, std::string_view content) {
  // Same directory as the target, so the rename stays on one file system and is atomic;
  // the process id keeps two writers of the same file off each other's temporary.
  const std::string temp = path + ".tmp." + std::to_string(::getpid());
  std::FILE* file = std::fopen(temp.c_str(), "wb");
  if (file == nullptr) failWrite(path, "cannot create '" + temp + "': " + errnoText());
  const bool written = std::fwrite(content.data(), 1, content.size(), file) == content.size();
  std::string error = written ? "" : errnoText();
  // fclose flushes, so it can be the call that hits a full disk.
  if (std::fclose(file) != 0 && written) error = errnoText();
  if (!error.empty()) {
    std::remove(temp.c_str());
    failWrite(path, error);
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    error = errnoText();
    std::remove(temp.c_str());
    failWrite(path, "rename from '" + temp + "' failed: " + error);
  }
}

}  // namespace skelgraph
