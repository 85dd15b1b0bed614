// GraphML writer (http://graphml.graphdrawing.org): the graph for graph tools. networkx's
// read_graphml and Gephi read the typed <key> declarations; Gephi also takes node data
// named x, y, z as the node's position.

#include "skelgraph/graph_formats.hpp"
#include "skelgraph/graph_io.hpp"

#include "core/number_text.hpp"
#include "formats/finite_vertices.hpp"
#include "formats/xml_text.hpp"

#include <stdexcept>

namespace skelgraph {
namespace {

struct Key {
  const char* domain;  // "node", "edge" or "graph"
  const char* name;
  const char* type;  // GraphML attr.type
};

// Key ids equal their names, so the file reads plainly and tools match either.
constexpr Key kKeys[] = {
    {"node", "kind", "string"},  {"node", "x", "double"},          {"node", "y", "double"},
    {"node", "z", "double"},     {"node", "clearance", "double"},  {"edge", "length", "double"},
    {"graph", "map", "string"},  {"graph", "complete", "boolean"}, {"graph", "version", "string"},
    {"graph", "meta", "string"},
};

void appendData(std::string& out, const char* indent, const char* key, std::string_view text) {
  out += indent;
  out += "<data key=\"";
  out += key;
  out += "\">";
  appendXmlText(out, text);
  out += "</data>\n";
}

void appendNumberData(std::string& out, const char* key, double value) {
  out += "   <data key=\"";
  out += key;
  out += "\">";
  appendNumber(out, value);
  out += "</data>\n";
}

}  // namespace

std::string graphToGraphMl(const SkeletonGraph& graph, bool include_timings) {
  // The meta text is made first: it also checks the meta numbers are finite.
  const std::string meta = graphMetaToJson(graph, include_timings);
  std::string out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<graphml xmlns=\"http://graphml.graphdrawing.org/xmlns\"\n"
      "    xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
      "    xsi:schemaLocation=\"http://graphml.graphdrawing.org/xmlns "
      "http://graphml.graphdrawing.org/xmlns/1.0/graphml.xsd\">\n";
  for (const Key& key : kKeys) {
    out += std::string(" <key id=\"") + key.name + "\" for=\"" + key.domain + "\" attr.name=\"" +
           key.name + "\" attr.type=\"" + key.type + "\"/>\n";
  }
  out += " <graph id=\"skeleton\" edgedefault=\"undirected\">\n";
  appendData(out, "  ", "map", graph.meta.map);
  appendData(out, "  ", "complete", graph.meta.complete ? "true" : "false");
  appendData(out, "  ", "version", graph.meta.version);
  appendData(out, "  ", "meta", meta);
  detail::checkFiniteVertices(graph);
  const std::size_t n = graph.vertices.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vertex& v = graph.vertices[i];
    out += "  <node id=\"n" + std::to_string(i) + "\">\n";
    appendData(out, "   ", "kind", toString(v.kind));
    appendNumberData(out, "x", v.position.x());
    appendNumberData(out, "y", v.position.y());
    appendNumberData(out, "z", v.position.z());
    appendNumberData(out, "clearance", v.clearance);
    out += "  </node>\n";
  }
  for (std::size_t i = 0; i < graph.edges.size(); ++i) {
    const Edge& e = graph.edges[i];
    if (e.source >= n || e.target >= n || e.source == e.target || !std::isfinite(e.length)) {
      throw std::runtime_error("cannot write graph: edge " + std::to_string(i) +
                               " is a self loop, names no vertex or has no finite length");
    }
    out += "  <edge id=\"e" + std::to_string(i) + "\" source=\"n" + std::to_string(e.source) +
           "\" target=\"n" + std::to_string(e.target) + "\">\n";
    appendNumberData(out, "length", e.length);
    out += "  </edge>\n";
  }
  out += " </graph>\n</graphml>\n";
  return out;
}

}  // namespace skelgraph
