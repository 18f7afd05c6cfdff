#pragma once
// A number as a message shows it: the shortest of fixed and exponent form, as printf's %g.

#include <cstdio>
#include <string>

namespace blankflat {

/// `x` with at most `significant` significant digits, trailing zeros dropped ("0.47", "1e+06").
inline std::string number_text(double x, int significant = 6) {
  char text[40];
  std::snprintf(text, sizeof text, "%.*g", significant, x);
  return text;
}

}  // namespace blankflat
