#pragma once
// One memory cap for every grid and index the library allocates (voxel distance fields,
// occupancy grids, planner tables). A map with a huge extent or a tiny resolution must fail
// with a clear message, not take the machine down.

#include <cstddef>
#include <stdexcept>
#include <string>

namespace skelgraph {

/// Default cap: 4 GiB. Front ends let people raise or lower it (the CLI: --memory-limit MB).
inline constexpr std::size_t kDefaultMemoryLimitBytes = std::size_t{4} << 30;

/// Thrown when an allocation would exceed the memory limit. The message names what needed
/// the memory, the needed and the allowed size, and what to change; a front end adds the name
/// of its own setting for the limit (the CLI's --memory-limit, Python's memory_limit_mb).
class MemoryLimitError : public std::runtime_error {
 public:
  MemoryLimitError(const std::string& what, std::size_t needed_bytes, std::size_t allowed_bytes)
      : std::runtime_error(what + " needs " + megabytes(needed_bytes) +
                           ", more than the memory limit of " + megabytes(allowed_bytes) +
                           ": raise the limit or coarsen the resolution"),
        needed_(needed_bytes),
        allowed_(allowed_bytes) {}

  std::size_t neededBytes() const { return needed_; }
  std::size_t allowedBytes() const { return allowed_; }

  static std::string megabytes(std::size_t bytes) {
    return std::to_string((bytes + (std::size_t{1} << 20) - 1) >> 20) + " MB";
  }

 private:
  std::size_t needed_;
  std::size_t allowed_;
};

/// Bytes of a limit given in MB (as --memory-limit and Python's memory_limit_mb take it);
/// above 1e9 MB it stays at 1e9 MB, where the product would overflow. Precondition: mb > 0.
inline std::size_t megabytesToBytes(double mb) {
  return std::size_t((mb < 1e9 ? mb : 1e9) * double(std::size_t{1} << 20));
}

/// Throws MemoryLimitError when needed_bytes > allowed_bytes.
inline void checkMemoryLimit(const std::string& what, std::size_t needed_bytes,
                             std::size_t allowed_bytes) {
  if (needed_bytes > allowed_bytes) throw MemoryLimitError(what, needed_bytes, allowed_bytes);
}

}  // namespace skelgraph
