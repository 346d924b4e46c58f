// The directory and the last component of a path as given ("out/x.h5" -> "out", "x.h5";
// "x.h5" -> ".", "x.h5"; "/x.h5" -> "/", "x.h5").
#pragma once

#include <string>

namespace fracfsi {

inline std::string path_dir(const std::string& p) {
  const auto s = p.find_last_of('/');
  return s == std::string::npos ? "." : (s == 0 ? "/" : p.substr(0, s));
}

inline std::string path_base(const std::string& p) {
  const auto s = p.find_last_of('/');
  return s == std::string::npos ? p : p.substr(s + 1);
}

}  // namespace fracfsi
