// Command-line options of the fracfsi tools (docs/cli.md): positional inputs, `-o OUT`,
// `--long-name value` (or --long-name=value), repeatable options, flags, --help, --version, --quiet.
// Every malformed value is a UsageError naming the option.
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

namespace fracfsi {

class Options {
 public:
  Options(std::string tool, std::string synopsis, std::string purpose);

  // Declarations (before parse). `group` sorts the --help listing.
  void flag(const std::string& name, const std::string& help);
  void option(const std::string& name, const std::string& metavar, const std::string& help,
              const std::string& default_value = "", bool repeatable = false);
  void positionals(const std::string& metavar, const std::string& help, int min_count, int max_count);
  void output(bool required);        // -o / --output FILE
  void epilog(const std::string& text) { epilog_ = text; }

  // Returns false if --help or --version was handled (already printed); throws UsageError.
  bool parse(int argc, char** argv);

  bool has(const std::string& name) const;          // given on the command line (or flag set)
  std::string get(const std::string& name) const;   // value or default
  std::vector<std::string> get_all(const std::string& name) const;
  double get_double(const std::string& name) const;
  long get_int(const std::string& name) const;
  bool get_bool(const std::string& name) const { return has(name); }
  // A comma-separated list of numbers: "0,0,-3e-4" (expect = 0: any length).
  std::vector<double> get_numbers(const std::string& name, int expect = 0) const;
  const std::vector<std::string>& inputs() const { return inputs_; }
  std::string output_path() const { return get("output"); }
  bool quiet() const { return has("quiet"); }
  const std::string& tool() const { return tool_; }
  const std::string& command_line() const { return command_; }
  std::string help_text() const;

  // Parsing helpers shared by tools: "NAME=1,2,3" -> ("NAME", {1,2,3}).
  static std::pair<std::string, std::vector<double>> name_numbers(const std::string& option, const std::string& value);
  static std::pair<std::string, std::string> name_value(const std::string& option, const std::string& value);
  static double to_double(const std::string& option, const std::string& text);
  static std::vector<std::string> split(const std::string& s, char sep);

 private:
  struct Spec {
    std::string metavar, help, default_value;
    bool is_flag = false, repeatable = false;
  };
  std::string tool_, synopsis_, purpose_, epilog_, command_;
  std::vector<std::string> order_;
  std::map<std::string, Spec> specs_;
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> inputs_;
  std::string pos_metavar_, pos_help_;
  int pos_min_ = 0, pos_max_ = 0;
  bool output_required_ = false, has_output_ = false;
};

}  // namespace fracfsi
