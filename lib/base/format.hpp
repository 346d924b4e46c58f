// Numbers in messages and metadata: printf's %g with a given number of significant digits
// (3 for log lines, 17 to round-trip a double).
#pragma once

#include <cstdio>
#include <string>

namespace fracfsi {

inline std::string format_number(double v, int significant = 3) {
  char b[40];
  std::snprintf(b, sizeof b, "%.*g", significant, v);
  return b;
}

}  // namespace fracfsi
