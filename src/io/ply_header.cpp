#include "io/ply_header.hpp"

#include "io/text_lines.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace skelgraph::io_detail {

namespace {

constexpr std::size_t kMaxHeaderBytes = 1 << 20;

[[noreturn]] void bad(const std::string& why) {
  throw std::runtime_error("unreadable header: " + why);
}

// PLY has two spellings for each type (the original "float" and the later "float32").
std::string canonicalType(const std::string& t) {
  static const std::map<std::string, std::string> names = {
      {"char", "int8"},   {"uchar", "uint8"},   {"short", "int16"},     {"ushort", "uint16"},
      {"int", "int32"},   {"uint", "uint32"},   {"float", "float32"},   {"double", "float64"},
      {"int8", "int8"},   {"uint8", "uint8"},   {"int16", "int16"},     {"uint16", "uint16"},
      {"int32", "int32"}, {"uint32", "uint32"}, {"float32", "float32"}, {"float64", "float64"}};
  const auto it = names.find(t);
  if (it == names.end()) bad("unknown property type '" + t + "'");
  return it->second;
}

std::vector<std::string> tokens(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string t; in >> t;) out.push_back(t);
  return out;
}

std::size_t toCount(const std::string& text) {
  std::size_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end) bad("element count '" + text + "' is not a count");
  return value;
}

void applyLine(const std::vector<std::string>& t, PlyHeader& h) {
  const std::string& key = t[0];
  if (key == "comment" || key == "obj_info") return;
  if (key == "format" && t.size() == 3) {
    h.format = t[1];
    if (h.format != "ascii" && h.format != "binary_little_endian" &&
        h.format != "binary_big_endian")
      bad("unknown format '" + h.format + "'");
  } else if (key == "element" && t.size() == 3) {
    const std::size_t count = toCount(t[2]);
    if (count > 0xffffffffu) bad("element " + t[1] + " count beyond 2^32");
    h.elements.push_back(PlyElement{t[1], count, {}});
  } else if (key == "property" && !h.elements.empty()) {
    if (t.size() == 3) {
      h.elements.back().properties.push_back({t[2], canonicalType(t[1]), ""});
    } else if (t.size() == 5 && t[1] == "list") {
      h.elements.back().properties.push_back({t[4], canonicalType(t[3]), canonicalType(t[2])});
    } else {
      bad("malformed property line");
    }
  } else {
    bad("unexpected line starting with '" + key.substr(0, 40) + "'");
  }
}

}  // namespace

std::size_t plyTypeBytes(const std::string& type) {
  if (type == "int8" || type == "uint8") return 1;
  if (type == "int16" || type == "uint16") return 2;
  if (type == "int32" || type == "uint32" || type == "float32") return 4;
  if (type == "float64") return 8;
  return 0;
}

const PlyElement* PlyHeader::vertex() const {
  for (const PlyElement& e : elements)
    if (e.name == "vertex") return &e;
  return nullptr;
}

std::size_t PlyHeader::faces() const {
  for (const PlyElement& e : elements)
    if (e.name == "face") return e.count;
  return 0;
}

PlyHeader readPlyHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open the file for reading");
  std::string prefix(kMaxHeaderBytes, '\0');
  in.read(prefix.data(), std::streamsize(prefix.size()));
  prefix.resize(std::size_t(in.gcount()));

  PlyHeader h;
  std::size_t pos = 0;
  bool first = true, done = false;
  while (!done && pos < prefix.size()) {
    const std::size_t nl = prefix.find('\n', pos);
    const std::size_t end = nl == std::string::npos ? prefix.size() : nl;
    std::string line = prefix.substr(pos, end - pos);
    pos = nl == std::string::npos ? prefix.size() : nl + 1;
    ++h.header_lines;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (first) {
      if (line != "ply") bad("first line is not 'ply'");
      first = false;
      continue;
    }
    const std::vector<std::string> t = tokens(line);
    if (t.empty()) continue;
    if (t[0] == "end_header") {
      done = true;
      h.data_offset = pos;
    } else {
      applyLine(t, h);
    }
  }
  if (!done) bad("no end_header line");
  if (h.format.empty()) bad("no format line");
  return h;
}

void checkPlyBody(const PlyHeader& h, const std::string& path) {
  const std::size_t file_bytes = std::filesystem::file_size(path);
  const std::size_t avail = file_bytes > h.data_offset ? file_bytes - h.data_offset : 0;
  const PlyElement* v = h.vertex();
  const std::string promise = "header promises " + std::to_string(v ? v->count : 0) + " vertices";
  if (h.format == "ascii") {
    std::size_t rows = 0;
    for (const PlyElement& e : h.elements) rows += e.count;
    std::ifstream in(path, std::ios::binary);
    in.seekg(std::streamoff(h.data_offset));
    // Rows come element by element, in header order.
    std::size_t element = 0, row_in_element = 0;
    const std::size_t lines = forEachAsciiRow(
        in, rows, h.header_lines + 1,
        [&](std::size_t line, const std::vector<std::string_view>& tokens) {
          while (row_in_element == h.elements[element].count) {
            ++element;
            row_in_element = 0;
          }
          ++row_in_element;
          requireNumbers(line, tokens);
          const PlyElement& e = h.elements[element];
          std::size_t need = 0;
          for (const PlyProperty& p : e.properties) {
            if (p.count_type.empty()) {
              ++need;
              continue;
            }
            std::size_t length = 0;
            const std::string_view text = need < tokens.size() ? tokens[need] : "";
            const auto [end, error] =
                std::from_chars(text.data(), text.data() + text.size(), length);
            if (error != std::errc() || end != text.data() + text.size())
              throw std::runtime_error("corrupt data: line " + std::to_string(line) +
                                       ": list length of " + e.name + "." + p.name +
                                       " is not a count");
            need += 1 + std::min(length, tokens.size());
          }
          if (tokens.size() != need)
            throw std::runtime_error("corrupt data: line " + std::to_string(line) + " has " +
                                     std::to_string(tokens.size()) + " values, a " + e.name +
                                     " row needs " + std::to_string(need));
        });
    if (lines < rows)
      throw std::runtime_error(promise + " (" + std::to_string(rows) +
                               " rows in all) but the data holds only " + std::to_string(lines) +
                               " lines (truncated file?)");
    return;
  }
  // A list costs at least its length field, so this is a lower bound for meshes and the
  // exact size for point clouds.
  std::size_t need = 0;
  for (const PlyElement& e : h.elements) {
    std::size_t row = 0;
    for (const PlyProperty& p : e.properties)
      row += plyTypeBytes(p.count_type.empty() ? p.type : p.count_type);
    if (row != 0 && e.count > (avail - std::min(need, avail)) / row)
      throw std::runtime_error(promise + " but the data holds only " + std::to_string(avail) +
                               " bytes (truncated file?)");
    need += row * e.count;
  }
}

}  // namespace skelgraph::io_detail
