#include "base/parse.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "base/error.hpp"

namespace fracfsi {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string part;
  while (std::getline(ss, part, sep)) out.push_back(part);
  if (!s.empty() && s.back() == sep) out.push_back("");
  return out;
}

double to_double(const std::string& option, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v))
    throw UsageError("option '--" + option + "': expected a finite number, got '" + text + "'");
  return v;
}

std::pair<std::string, std::string> name_value(const std::string& option, const std::string& value) {
  auto eq = value.find('=');
  if (eq == std::string::npos || eq == 0)
    throw UsageError("option '--" + option + "': expected NAME=VALUE, got '" + value + "'");
  return {value.substr(0, eq), value.substr(eq + 1)};
}

std::pair<std::string, std::vector<double>> name_numbers(const std::string& option, const std::string& value) {
  auto [name, rest] = name_value(option, value);
  std::vector<double> v;
  for (const auto& p : split(rest, ',')) v.push_back(to_double(option, p));
  return {name, v};
}

}  // namespace fracfsi
