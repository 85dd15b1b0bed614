#pragma once
// Reading back the parameters a graph records (GraphMeta::params: name -> JSON text, as
// paramValuesJson() writes them). Every reader goes through here, so that a bool, an int
// and a float read the same way wherever a graph's parameters are needed.

#include "skelgraph/params.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace skelgraph {

/// Parameter name -> value as JSON text ("0.25", "100", "true"), the form GraphMeta keeps.
using RecordedParams = std::vector<std::pair<std::string, std::string>>;

/// What paramsFromMeta() made of a graph's recorded parameters.
struct MetaParams {
  /// The recorded values over the defaults; the plain defaults when the recorded set as a
  /// whole is out of range.
  SkeletonParams params;
  /// One line per entry left out: a name this version does not know (a graph written by
  /// another version), a value that does not parse, or the range check that sent every
  /// value back to the defaults. Empty for a graph this version built.
  std::vector<std::string> ignored;
};

/// The parameters a graph was built with. A graph that records no inside_fraction was
/// built before that restriction existed, so it reads as 0 (off), as that build ran.
MetaParams paramsFromMeta(const RecordedParams& recorded);

/// One recorded parameter as a number (a bool as 1 or 0), parsed by the parameter's own
/// type; nullopt when the graph does not record it, the name is unknown or the value does
/// not parse. For readers that must tell "not recorded" from the default.
std::optional<double> metaParam(const RecordedParams& recorded, std::string_view name);

}  // namespace skelgraph
