// Parsing a graph's recorded parameters with the same rules as --set and parameter files.

#include "skelgraph/meta_params.hpp"

#include "params/param_fields.hpp"

#include <stdexcept>
#include <variant>

namespace skelgraph {

MetaParams paramsFromMeta(const RecordedParams& recorded) {
  MetaParams out;
  out.params.inside_fraction = 0;
  for (const auto& [name, text] : recorded) {
    try {
      setParam(out.params, name, text);
    } catch (const std::invalid_argument& error) {
      out.ignored.emplace_back(error.what());
    }
  }
  try {
    out.params.validate();
  } catch (const std::invalid_argument& error) {
    out.ignored.push_back(std::string(error.what()) + ": all parameters read as the defaults");
    out.params = SkeletonParams{};
  }
  return out;
}

std::optional<double> metaParam(const RecordedParams& recorded, std::string_view name) {
  const detail::ParamField* field = detail::findParamField(name);
  if (field == nullptr) return std::nullopt;
  for (const auto& [key, text] : recorded) {
    if (key != name) continue;
    SkeletonParams scratch;
    try {
      setParam(scratch, name, text);
    } catch (const std::invalid_argument&) {
      return std::nullopt;
    }
    return std::visit([&](auto member) { return static_cast<double>(scratch.*member); },
                      field->member);
  }
  return std::nullopt;
}

}  // namespace skelgraph
