// Range checks and value listing, both driven by the parameter table.

#include "skelgraph/params.hpp"

#include "core/json_number.hpp"
#include "params/param_fields.hpp"

#include <stdexcept>
#include <string>
#include <type_traits>

namespace skelgraph {
namespace {

// Parameters that must exceed a multiple of another one (checked after the single ranges,
// so the messages about single fields come first).
struct GreaterThan {
  double SkeletonParams::*field;
  const char* field_name;
  double factor;
  double SkeletonParams::*other;
  const char* other_name;
  const char* why;
};

constexpr GreaterThan kCrossChecks[] = {
    {&SkeletonParams::max_ray_length, "max_ray_length", 1.0, &SkeletonParams::search_margin,
     "search_margin", "rays shorter than the margin can never reach free space"},
    {&SkeletonParams::max_expansion_ray_length, "max_expansion_ray_length", 2.0,
     &SkeletonParams::search_margin, "search_margin",
     "a new node must fit beyond the frontier with clearance on both sides"},
};

double asDouble(const SkeletonParams& params, const detail::FieldPointer& member) {
  return std::visit([&](auto pointer) { return static_cast<double>(params.*pointer); }, member);
}

}  // namespace

void SkeletonParams::validate() const {
  for (const detail::ParamField& field : detail::paramFields()) {
    const double value = asDouble(*this, field.member);
    if (!detail::inRange(field.info, value)) {
      throw std::invalid_argument("parameter '" + field.info.name +
                                  "' = " + detail::formatNumber(value) +
                                  " is out of range: allowed " + formatRange(field.info));
    }
  }
  for (const GreaterThan& check : kCrossChecks) {
    const double value = this->*check.field;
    const double other = this->*check.other;
    if (!(value > check.factor * other)) {
      const std::string bound = check.factor == 1.0
                                    ? std::string(check.other_name)
                                    : detail::formatNumber(check.factor) + " x " + check.other_name;
      throw std::invalid_argument("parameter '" + std::string(check.field_name) +
                                  "' = " + detail::formatNumber(value) + " must be greater than " +
                                  bound + " = " + detail::formatNumber(check.factor * other) +
                                  " (" + check.why + ")");
    }
  }
}

std::vector<std::pair<std::string, std::variant<double, int, bool>>> paramValues(
    const SkeletonParams& params) {
  std::vector<std::pair<std::string, std::variant<double, int, bool>>> values;
  for (const detail::ParamField& field : detail::paramFields()) {
    std::visit([&](auto pointer) { values.emplace_back(field.info.name, params.*pointer); },
               field.member);
  }
  return values;
}

std::vector<std::pair<std::string, std::string>> paramValuesJson(const SkeletonParams& params) {
  std::vector<std::pair<std::string, std::string>> texts;
  for (const auto& entry : paramValues(params)) {
    // JSON's spelling of each value, so the graph file reads back to the same text.
    // (`entry`, not a structured binding: clang before 16 cannot capture those.)
    const std::string& name = entry.first;
    std::visit(
        [&](auto v) {
          if constexpr (std::is_same_v<decltype(v), bool>) {
            texts.emplace_back(name, v ? "true" : "false");
          } else if constexpr (std::is_same_v<decltype(v), int>) {
            texts.emplace_back(name, std::to_string(v));
          } else {
            texts.emplace_back(name, jsonNumberText(v));
          }
        },
        entry.second);
  }
  return texts;
}

}  // namespace skelgraph
