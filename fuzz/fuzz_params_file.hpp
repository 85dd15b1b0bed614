#pragma once
// One fuzz run of loadParamsFile: load or throw std::runtime_error / std::invalid_argument,
// leaving the caller's params untouched on failure.

#include "fuzz_input_file.hpp"
#include "skelgraph/params.hpp"
#include "skelgraph/params_file.hpp"

#include <cstdlib>
#include <stdexcept>

namespace skelgraph::fuzz {

inline void loadParamsOnce(InputFile& file, const std::uint8_t* data, std::size_t size) {
  SkeletonParams params;
  try {
    loadParamsFile(params, file.write(data, size));
    params.validate();
  } catch (const std::runtime_error&) {
  } catch (const std::invalid_argument&) {
  }
}

}  // namespace skelgraph::fuzz
