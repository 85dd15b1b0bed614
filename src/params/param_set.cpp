// Setting parameters from text (--set key=value, YAML scalars): parsing and name suggestions.

#include "skelgraph/params.hpp"

#include "skelgraph/file_util.hpp"

#include "params/param_fields.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <stdexcept>
#include <system_error>

namespace skelgraph {
namespace {

std::string_view trim(std::string_view text) {
  const auto is_space = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  return text;
}

// from_chars accepts neither a leading '+' nor trailing text; both are common in
// hand-written values, but only the '+' is harmless.
std::string_view dropPlus(std::string_view text) {
  if (text.size() > 1 && text.front() == '+' && text[1] != '-' && text[1] != '+') {
    text.remove_prefix(1);
  }
  return text;
}

bool parseValue(std::string_view text, double& out) {
  text = dropPlus(text);
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), out);
  return error == std::errc() && end == text.data() + text.size();
}

// Whole numbers only: "1.5" or "1e3" for a count is more likely a mistake than intended.
bool parseValue(std::string_view text, int& out) {
  text = dropPlus(text);
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), out);
  return error == std::errc() && end == text.data() + text.size();
}

bool parseValue(std::string_view text, bool& out) {
  const std::string word = toLowerAscii(text);
  if (word == "true" || word == "1" || word == "yes" || word == "on") {
    out = true;
    return true;
  }
  if (word == "false" || word == "0" || word == "no" || word == "off") {
    out = false;
    return true;
  }
  return false;
}

const char* expectedText(double) {
  return "a float (a number such as 0.25 or 1e-2)";
}
const char* expectedText(int) {
  return "an int (a whole number such as 100)";
}
const char* expectedText(bool) {
  return "a bool (true/false, yes/no, on/off or 1/0)";
}

std::string allNames() {
  std::string names;
  for (const ParamInfo& info : paramTable()) names += (names.empty() ? "" : ", ") + info.name;
  return names;
}

std::size_t editDistance(std::string_view a, std::string_view b) {
  // Two rows of the Levenshtein table suffice.
  std::vector<std::size_t> previous(b.size() + 1);
  std::vector<std::size_t> current(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) previous[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    current[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitution = previous[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, substitution});
    }
    std::swap(previous, current);
  }
  return previous[b.size()];
}

}  // namespace

std::string nearestName(std::string_view name, const std::vector<std::string>& candidates) {
  // Compare case-insensitively and with '-' as '_': "Max-Nodes" is clearly max_nodes.
  const auto normal = [](std::string_view text) {
    std::string out = toLowerAscii(text);
    std::replace(out.begin(), out.end(), '-', '_');
    return out;
  };
  const std::string wanted = normal(name);
  const std::size_t limit = std::max<std::size_t>(2, name.size() / 3);
  std::string best;
  std::size_t best_distance = limit + 1;
  for (const std::string& candidate : candidates) {
    const std::size_t distance = editDistance(wanted, normal(candidate));
    if (distance < best_distance) {
      best_distance = distance;
      best = candidate;
    }
  }
  return best;
}

std::string nearestParamName(std::string_view name) {
  std::vector<std::string> names;
  for (const ParamInfo& info : paramTable()) names.push_back(info.name);
  return nearestName(name, names);
}

void setParam(SkeletonParams& params, std::string_view name, std::string_view value) {
  const detail::ParamField* field = detail::findParamField(name);
  if (field == nullptr) {
    const std::string nearest = nearestParamName(name);
    throw std::invalid_argument("unknown parameter '" + std::string(name) + "' " +
                                (nearest.empty() ? "(valid parameters: " + allNames() + ")"
                                                 : "(did you mean '" + nearest + "'?)"));
  }
  const std::string_view text = trim(value);
  std::visit(
      [&](auto pointer) {
        auto parsed = params.*pointer;
        if (!parseValue(text, parsed)) {
          throw std::invalid_argument("invalid value '" + std::string(value) + "' for parameter '" +
                                      field->info.name + "': expected " + expectedText(parsed));
        }
        params.*pointer = parsed;
      },
      field->member);
}

void applyOverride(SkeletonParams& params, std::string_view key_equals_value) {
  const std::size_t equals = key_equals_value.find('=');
  if (equals == std::string_view::npos) {
    throw std::invalid_argument("override '" + std::string(key_equals_value) +
                                "' is not of the form key=value");
  }
  const std::string_view key = trim(key_equals_value.substr(0, equals));
  if (key.empty()) {
    throw std::invalid_argument("override '" + std::string(key_equals_value) +
                                "' has no parameter name before '='");
  }
  setParam(params, key, key_equals_value.substr(equals + 1));
}

}  // namespace skelgraph
