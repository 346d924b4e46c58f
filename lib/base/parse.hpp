// Text to values for option and scene-file parsing: every malformed value is a UsageError naming
// the option (docs/cli.md). Shared by the options layer (app/) and the physics' own value syntax
// (solid/loads: NAME=UX,free,UZ; fluid/diagnostics: NAME=POINT,NORMAL).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace fracfsi {

// "a,b,,c" -> {a, b, "", c} (a trailing separator gives a trailing empty part).
std::vector<std::string> split(const std::string& s, char sep);
// A finite number, or UsageError "option '--OPTION': expected a finite number, got 'TEXT'".
double to_double(const std::string& option, const std::string& text);
// "NAME=VALUE" -> (NAME, VALUE).
std::pair<std::string, std::string> name_value(const std::string& option, const std::string& value);
// "NAME=1,2,3" -> (NAME, {1, 2, 3}).
std::pair<std::string, std::vector<double>> name_numbers(const std::string& option, const std::string& value);

}  // namespace fracfsi
