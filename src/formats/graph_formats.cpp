// Choosing a graph format by name or extension, and writing any of them atomically.

#include "skelgraph/graph_formats.hpp"

#include "skelgraph/file_util.hpp"
#include "skelgraph/graph_io.hpp"

#include <stdexcept>

namespace skelgraph {
namespace {

std::string formatList() {
  std::string list;
  for (GraphFormat f : graphFormats())
    list += (list.empty() ? "" : ", ") + std::string(toString(f));
  return list;
}

}  // namespace

const char* toString(GraphFormat format) {
  switch (format) {
    case GraphFormat::Json:
      return "json";
    case GraphFormat::GraphMl:
      return "graphml";
    case GraphFormat::Ply:
      return "ply";
    case GraphFormat::Obj:
      return "obj";
  }
  return "?";
}

std::vector<GraphFormat> graphFormats() {
  return {GraphFormat::Json, GraphFormat::GraphMl, GraphFormat::Ply, GraphFormat::Obj};
}

GraphFormat chooseGraphFormat(const std::string& path, std::string_view format_name) {
  const std::vector<GraphFormat> formats = graphFormats();
  if (!format_name.empty()) {
    const std::string name = toLowerAscii(format_name);
    for (GraphFormat f : formats) {
      if (name == toString(f)) return f;
    }
    throw std::invalid_argument("unknown graph format '" + std::string(format_name) +
                                "' (formats: " + formatList() + ")");
  }
  const std::string ext = lowercaseExtension(path);
  for (GraphFormat f : formats) {
    if (ext.size() > 1 && ext[0] == '.' && ext.compare(1, std::string::npos, toString(f)) == 0) {
      return f;
    }
  }
  throw std::invalid_argument(
      path + ": cannot tell the graph format from the extension '" + ext +
      "'; name the file .json, .graphml, .ply or .obj, or name the format (" + formatList() + ")");
}

std::string graphToText(const SkeletonGraph& graph, GraphFormat format, bool include_timings) {
  switch (format) {
    case GraphFormat::Json:
      return graphToJson(graph, include_timings);
    case GraphFormat::GraphMl:
      return graphToGraphMl(graph, include_timings);
    case GraphFormat::Ply:
      return graphToPly(graph);
    case GraphFormat::Obj:
      return graphToObj(graph);
  }
  throw std::invalid_argument("unknown graph format");
}

void saveGraphAs(const SkeletonGraph& graph, const std::string& path, GraphFormat format,
                 bool include_timings) {
  std::string text;
  try {
    text = graphToText(graph, format, include_timings);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  writeFileAtomically(path, text);
}

}  // namespace skelgraph
