// \brief Numbers as messages print them: six significant digits, exponent where needed
// (1e-300, not 300 digits; -1e-12, not -0.000000).
#pragma once

#include <cstdio>
#include <string>

namespace bubblesim {

inline std::string numberText(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

}  // namespace bubblesim
