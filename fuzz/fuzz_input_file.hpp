#pragma once
// The loaders take paths (PCL reads files), so each fuzz input is written to one temporary
// file per process, named with the extension the loader dispatches on.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace skelgraph::fuzz {

class InputFile {
 public:
  explicit InputFile(const std::string& extension)
      : path_((std::filesystem::temp_directory_path() /
               ("skelgraph_fuzz_" + std::to_string(::getpid()) + extension))
                  .string()) {}
  ~InputFile() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  /// Replaces the file's content with the input; returns the path.
  const std::string& write(const std::uint8_t* data, std::size_t size) {
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    return path_;
  }

 private:
  std::string path_;
};

}  // namespace skelgraph::fuzz
