#pragma once
// Numbers as text for the file writers: the shortest form that reads back as the same
// value (std::to_chars), independent of the locale and identical on every run.

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

namespace skelgraph {

template <typename Real>
void appendNumber(std::string& out, Real value) {
  // NaN and infinity have no portable spelling in any of our formats.
  if (!std::isfinite(value)) throw std::runtime_error("cannot write a non-finite number");
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

template <typename Real>
std::string numberText(Real value) {
  std::string out;
  appendNumber(out, value);
  return out;
}

}  // namespace skelgraph
