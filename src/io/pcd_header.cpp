#include "io/pcd_header.hpp"

#include "io/text_lines.hpp"

#include <array>
#include <charconv>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace skelgraph::io_detail {

namespace {

// A real header is a few hundred bytes; a file without a DATA line in its first MiB is not PCD
// (and we must not read a whole binary blob line by line looking for one).
constexpr std::size_t kMaxHeaderBytes = 1 << 20;

[[noreturn]] void bad(const std::string& why) {
  throw std::runtime_error("unreadable header: " + why);
}

std::vector<std::string> tokens(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string t; in >> t;) out.push_back(t);
  return out;
}

std::size_t toSize(const std::string& text, const std::string& keyword) {
  std::size_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end) bad(keyword + " value '" + text + "' is not a count");
  return value;
}

void checkFieldTypes(const std::vector<PcdField>& fields) {
  for (const PcdField& f : fields) {
    const bool ok_float = f.type == 'F' && (f.size == 4 || f.size == 8);
    const bool ok_int = (f.type == 'I' || f.type == 'U') &&
                        (f.size == 1 || f.size == 2 || f.size == 4 || f.size == 8);
    if (!ok_float && !ok_int)
      bad("field " + f.name + " has TYPE " + f.type + " with SIZE " + std::to_string(f.size));
    if (f.count == 0) bad("field " + f.name + " has COUNT 0");
  }
}

// Applies one "KEYWORD values..." line; returns true on the DATA line, which ends the header.
bool applyLine(const std::vector<std::string>& t, PcdHeader& h, std::size_t& width,
               std::size_t& height, bool& have_points) {
  const std::string& key = t[0];
  const std::size_t n = t.size() - 1;
  auto perField = [&](auto&& set) {
    if (n != h.fields.size())
      bad(key + " lists " + std::to_string(n) + " values for " + std::to_string(h.fields.size()) +
          " fields");
    for (std::size_t i = 0; i < n; ++i) set(h.fields[i], t[i + 1]);
  };
  if (key == "VERSION" || key == "VIEWPOINT") return false;
  if (key == "FIELDS" || key == "COLUMNS") {  // COLUMNS: the pre-0.7 name
    if (n == 0) bad("FIELDS is empty");
    h.fields.assign(n, PcdField{});
    for (std::size_t i = 0; i < n; ++i) h.fields[i].name = t[i + 1];
  } else if (key == "SIZE") {
    perField([&](PcdField& f, const std::string& v) { f.size = toSize(v, key); });
  } else if (key == "TYPE") {
    perField([&](PcdField& f, const std::string& v) {
      if (v.size() != 1) bad("TYPE '" + v + "' is not one of F I U");
      f.type = v[0];
    });
  } else if (key == "COUNT") {
    perField([&](PcdField& f, const std::string& v) { f.count = toSize(v, key); });
  } else if (key == "WIDTH" && n == 1) {
    width = toSize(t[1], key);
  } else if (key == "HEIGHT" && n == 1) {
    height = toSize(t[1], key);
  } else if (key == "POINTS" && n == 1) {
    h.points = toSize(t[1], key);
    have_points = true;
  } else if (key == "DATA" && n == 1) {
    h.encoding = t[1];
    if (h.encoding != "ascii" && h.encoding != "binary" && h.encoding != "binary_compressed")
      bad("unknown DATA encoding '" + h.encoding + "'");
    return true;
  } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS" || key == "DATA") {
    bad("malformed " + key + " line (expected one value)");
  } else {
    bad("unexpected line starting with '" + key.substr(0, 40) + "'");
  }
  return false;
}

std::uint32_t readLe32(const unsigned char* b) {
  return std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 |
         std::uint32_t(b[3]) << 24;
}

}  // namespace

std::size_t PcdHeader::pointBytes() const {
  std::size_t bytes = 0;
  for (const PcdField& f : fields) bytes += f.size * f.count;
  return bytes;
}

PcdHeader readPcdHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open the file for reading");
  // Read a bounded prefix: a binary file with no newline must not be slurped whole.
  std::string prefix(kMaxHeaderBytes, '\0');
  in.read(prefix.data(), std::streamsize(prefix.size()));
  prefix.resize(std::size_t(in.gcount()));

  PcdHeader h;
  std::size_t width = 0, height = 1;
  bool have_width = false, have_points = false, done = false;
  std::size_t pos = 0;
  while (!done && pos < prefix.size()) {
    const std::size_t nl = prefix.find('\n', pos);
    const std::size_t end = nl == std::string::npos ? prefix.size() : nl;
    std::string line = prefix.substr(pos, end - pos);
    pos = nl == std::string::npos ? prefix.size() : nl + 1;
    ++h.header_lines;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    for (const char c : line) {
      const auto u = static_cast<unsigned char>(c);
      if ((u < 0x20 && c != '\t') || u > 0x7e) bad("binary bytes in the header (not a PCD file?)");
    }
    const std::vector<std::string> t = tokens(line);
    if (t.empty() || t[0][0] == '#') continue;
    if (t[0] == "WIDTH") have_width = true;
    done = applyLine(t, h, width, height, have_points);
    h.data_offset = pos;
  }
  if (!done && prefix.size() == kMaxHeaderBytes) bad("no DATA line in the first MiB");
  if (!done) bad("no DATA line");
  if (h.fields.empty()) bad("no FIELDS line");
  for (const PcdField& f : h.fields)
    if (f.size == 0) bad("no SIZE for field " + f.name);
  checkFieldTypes(h.fields);
  if (!have_width && !have_points) bad("neither WIDTH nor POINTS given");
  // PCL counts points in 32 bits; larger values are corrupt and would overflow below.
  constexpr std::size_t kMaxCount = 0xffffffffu;
  if (width > kMaxCount || height > kMaxCount || h.points > kMaxCount ||
      (height != 0 && width > kMaxCount / height))
    bad("point count beyond 2^32");
  if (!have_points) h.points = width * height;
  if (have_width && width * height != h.points)
    bad("WIDTH x HEIGHT = " + std::to_string(width * height) +
        " but POINTS = " + std::to_string(h.points));
  return h;
}

void checkPcdBody(const PcdHeader& h, const std::string& path) {
  const std::size_t file_bytes = std::filesystem::file_size(path);
  const std::size_t avail = file_bytes > h.data_offset ? file_bytes - h.data_offset : 0;
  const std::size_t need_per_point = h.pointBytes();
  const std::string promise = "header promises " + std::to_string(h.points) + " points";
  if (h.encoding == "binary") {
    if (h.points > avail / need_per_point)
      throw std::runtime_error(promise + " (" + std::to_string(h.points * need_per_point) +
                               " bytes) but the data holds only " + std::to_string(avail) +
                               " bytes (truncated file?)");
    return;
  }
  std::ifstream in(path, std::ios::binary);
  in.seekg(std::streamoff(h.data_offset));
  if (h.encoding == "binary_compressed") {
    std::array<unsigned char, 8> sizes{};
    if (avail < sizes.size() || !in.read(reinterpret_cast<char*>(sizes.data()), 8))
      throw std::runtime_error(promise + " but the compressed data is missing (truncated file?)");
    const std::size_t packed = readLe32(sizes.data());
    const std::size_t unpacked = readLe32(sizes.data() + 4);
    if (unpacked != h.points * need_per_point)
      throw std::runtime_error(
          "corrupt data: " + promise + " (" + std::to_string(h.points * need_per_point) +
          " bytes) but the compressed block unpacks to " + std::to_string(unpacked) + " bytes");
    if (packed == 0 || packed > avail - sizes.size())
      throw std::runtime_error("truncated data: the compressed block claims " +
                               std::to_string(packed) + " bytes, the file holds " +
                               std::to_string(avail - sizes.size()));
    return;
  }
  std::size_t values = 0;
  for (const PcdField& f : h.fields) values += f.count;
  const std::size_t lines = forEachAsciiRow(
      in, h.points, h.header_lines + 1,
      [&](std::size_t line, const std::vector<std::string_view>& tokens) {
        if (tokens.size() != values)
          throw std::runtime_error("corrupt data: line " + std::to_string(line) + " has " +
                                   std::to_string(tokens.size()) + " values, the header's fields " +
                                   std::to_string(values));
        requireNumbers(line, tokens);
      });
  if (lines < h.points)
    throw std::runtime_error(promise + " but the data holds only " + std::to_string(lines) +
                             " lines (truncated file?)");
}

}  // namespace skelgraph::io_detail
