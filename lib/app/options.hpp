// Command-line options of the fracfsi tools (docs/cli.md): positional inputs, `-o OUT`,
// `--long-name value` (or --long-name=value), repeatable options, flags, --help, --version, --quiet.
// Every malformed value is a UsageError naming the option.
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "base/parse.hpp"  // split, to_double, name_value, name_numbers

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
  // An old name of option `name`, kept for one release (docs/cli.md, "Vocabulary"): accepted as
  // `name`, with the one-line notice "TOOL: --OLD is deprecated, use --NAME" on stderr; --help lists
  // it under "Deprecated names" only.
  void alias(const std::string& old_name, const std::string& name);
  void epilog(const std::string& text) { epilog_ = text; }

  // Returns false if --help or --version was handled (already printed); throws UsageError.
  bool parse(int argc, char** argv);

  // The declared name of `name` (itself, or the new name of an old alias); its repeatability.
  std::string canonical(const std::string& name) const;
  bool repeatable(const std::string& name) const;
  bool has(const std::string& name) const;          // given on the command line (or flag set)
  std::string get(const std::string& name) const;   // value or default
  std::vector<std::string> get_all(const std::string& name) const;
  double get_double(const std::string& name) const;
  long get_int(const std::string& name) const;
  // The same with a range, a UsageError naming the option otherwise (no silent clamping).
  double get_positive(const std::string& name) const;                  // > 0
  long get_int(const std::string& name, long lo, long hi) const;       // in [lo, hi]
  // One of `choices`, or UsageError "option '--NAME': unknown value 'X' (one of: a, b)".
  std::string get_choice(const std::string& name, const std::vector<std::string>& choices) const;
  bool get_bool(const std::string& name) const { return has(name); }
  // A comma-separated list of numbers: "0,0,-3e-4" (expect = 0: any length).
  std::vector<double> get_numbers(const std::string& name, int expect = 0) const;
  const std::vector<std::string>& inputs() const { return inputs_; }
  std::string output_path() const { return get("output"); }
  bool quiet() const { return has("quiet"); }
  const std::string& tool() const { return tool_; }
  const std::string& command_line() const { return command_; }
  std::string help_text() const;

 private:
  struct Spec {
    std::string metavar, help, default_value;
    bool is_flag = false, repeatable = false;
  };
  std::string tool_, synopsis_, purpose_, epilog_, command_;
  std::vector<std::string> order_;
  std::map<std::string, Spec> specs_;
  std::vector<std::pair<std::string, std::string>> aliases_;  // (old, new) in declaration order
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> inputs_;
  std::string pos_metavar_, pos_help_;
  int pos_min_ = 0, pos_max_ = 0;
  bool output_required_ = false, has_output_ = false;
};

// A default value for --help from the parameter struct's own default: %g without exponent padding
// (1e-4 -> "0.0001", 1e-9 -> "1e-9"), so that each default is written once.
std::string default_text(double v);

}  // namespace fracfsi
