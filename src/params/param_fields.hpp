#pragma once
// The one table behind paramTable(), setParam(), validate() and paramValues(): each entry
// couples a field's public description with a pointer to the field, so adding a parameter
// means adding one line to param_fields.cpp and nothing else.

#include "skelgraph/params.hpp"

#include <string>
#include <variant>
#include <vector>

namespace skelgraph::detail {

using FieldPointer =
    std::variant<double SkeletonParams::*, int SkeletonParams::*, bool SkeletonParams::*>;

struct ParamField {
  ParamInfo info;
  FieldPointer member;
};

/// Every parameter, in declaration order of SkeletonParams.
const std::vector<ParamField>& paramFields();

/// The entry named `name`, or nullptr.
const ParamField* findParamField(std::string_view name);

/// Whether `value` lies in the field's allowed range (NaN never does).
bool inRange(const ParamInfo& info, double value);

/// Shortest text that reads back as the same number: "0.25", "-1", "1e+06".
std::string formatNumber(double value);

}  // namespace skelgraph::detail
