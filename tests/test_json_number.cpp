// The core library spells the parameters' numbers in the graph's meta itself; the spelling
// must be nlohmann_json's, which reads those files (and wrote them before), digit for digit.
#include "core/json_number.hpp"
#include "skelgraph/params.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

std::string nlohmannText(double v) {
  return nlohmann::json(v).dump();
}

TEST(JsonNumberText, MatchesNlohmannOnEdgeCases) {
  const std::vector<double> values = {0.0,      -0.0,      1.0,
                                      -1.0,     0.25,      0.1,
                                      0.3,      1e-4,      1e-5,
                                      1.5e-5,   0.0001234, 1e15,
                                      1e16,     1.5e16,    123456789012345.0,
                                      1e21,     1e100,     1e-100,
                                      2.5e-300, 5e-324,    1.7976931348623157e308,
                                      100.0,    12.5,      3.14159};
  for (double v : values) EXPECT_EQ(skelgraph::jsonNumberText(v), nlohmannText(v)) << v;
}

// Numbers as a person types them (--set, parameter files): decimal text, read as a double.
// nlohmann's Grisu2 sometimes prints more digits than the shortest (-1.9639999999999998e-05
// for -1.964e-05); there the texts may differ, but ours is the shorter and both read back to
// the same double. Everywhere else they are the same text.
TEST(JsonNumberText, MatchesNlohmannOnDecimalsAPersonWrites) {
  int differing = 0;
  for (int k = -20000; k <= 20000; ++k) {
    for (int exponent : {-9, -6, -3, -2, -1, 0, 3, 9, 14}) {
      const std::string typed = std::to_string(k) + "e" + std::to_string(exponent);
      const double v = std::strtod(typed.c_str(), nullptr);
      const std::string ours = skelgraph::jsonNumberText(v);
      const std::string theirs = nlohmannText(v);
      ASSERT_EQ(std::strtod(ours.c_str(), nullptr), v) << typed;
      if (ours == theirs) continue;
      ++differing;
      ASSERT_LT(ours.size(), theirs.size()) << typed << ": " << ours << " vs " << theirs;
      ASSERT_EQ(nlohmann::json::parse(ours).get<double>(), v) << typed;
    }
  }
  EXPECT_LT(differing, 20001 * 9 / 1000) << "more than 0.1 % of the texts differ";
}

TEST(JsonNumberText, EveryPresetsValuesMatch) {
  for (const std::string& name : skelgraph::presetNames()) {
    for (const auto& [field, value] : skelgraph::paramValues(skelgraph::preset(name))) {
      const std::string expected =
          std::visit([](auto v) { return nlohmann::json(v).dump(); }, value);
      bool found = false;
      for (const auto& [text_field, text] : skelgraph::paramValuesJson(skelgraph::preset(name))) {
        if (text_field != field) continue;
        found = true;
        EXPECT_EQ(text, expected) << name << "." << field;
      }
      EXPECT_TRUE(found) << field;
    }
  }
}

TEST(JsonNumberText, RefusesNonFinite) {
  EXPECT_THROW(skelgraph::jsonNumberText(std::nan("")), std::invalid_argument);
  EXPECT_THROW(skelgraph::jsonNumberText(INFINITY), std::invalid_argument);
}

}  // namespace
