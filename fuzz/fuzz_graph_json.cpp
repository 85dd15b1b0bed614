// libFuzzer target: the graph file reader. A graph it accepts must also write, and read
// back to the same text (the writer and the reader agree on every graph the reader allows).
#include "skelgraph/graph_io.hpp"

#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  skelgraph::SkeletonGraph graph;
  try {
    graph = skelgraph::graphFromJson(text);
  } catch (const std::runtime_error&) {
    return 0;
  }
  const std::string written = skelgraph::graphToJson(graph);
  if (skelgraph::graphToJson(skelgraph::graphFromJson(written)) != written) std::abort();
  return 0;
}
