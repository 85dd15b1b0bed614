#pragma once
// A double as JSON number text, spelled as nlohmann_json spells it (the shortest digits that
// read back to the same value; fixed notation with a ".0" for whole numbers from 1e-4 to
// 1e15, "1e-05" style outside), so that the graph's meta reads the same whichever of the two
// wrote it, and the core library needs no JSON library.

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace skelgraph {

inline std::string jsonNumberText(double value) {
  if (!std::isfinite(value))
    throw std::invalid_argument("JSON has no spelling for NaN or infinity");
  std::string out = std::signbit(value) ? "-" : "";
  if (value == 0.0) return out + "0.0";
  // Shortest round-trip digits, as "d.ddde+XX".
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, std::fabs(value),
                                    std::chars_format::scientific);
  const std::string text(buffer, result.ptr);
  const std::size_t e_at = text.find('e');
  std::string digits = text.substr(0, e_at);
  if (digits.size() > 1) digits.erase(1, 1);  // the '.'
  const int k = static_cast<int>(digits.size());
  const int n = std::atoi(text.c_str() + e_at + 1) + 1;  // digits before the decimal point
  constexpr int kMinExponent = -4;
  constexpr int kMaxExponent = 15;
  if (k <= n && n <= kMaxExponent) return out + digits + std::string(n - k, '0') + ".0";
  if (0 < n && n <= kMaxExponent) return out + digits.substr(0, n) + "." + digits.substr(n);
  if (kMinExponent < n && n <= 0) return out + "0." + std::string(-n, '0') + digits;
  out += digits[0];
  if (k > 1) {
    out += '.';
    out.append(digits, 1, std::string::npos);
  }
  const int exponent = n - 1;
  const int magnitude = std::abs(exponent);
  out += exponent < 0 ? "e-" : "e+";
  if (magnitude < 10) out += "0";
  return out + std::to_string(magnitude);
}

}  // namespace skelgraph
