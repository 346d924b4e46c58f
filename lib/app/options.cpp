#include "app/options.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "base/error.hpp"
#include "base/format.hpp"
#include "base/memory_limit.hpp"
#include "base/parallel.hpp"

namespace fracfsi {

Options::Options(std::string tool, std::string synopsis, std::string purpose)
    : tool_(std::move(tool)), synopsis_(std::move(synopsis)), purpose_(std::move(purpose)) {
  flag("help", "print this help and exit");
  flag("version", "print the fracfsi version and exit");
  flag("quiet", "no progress output on stderr (errors and the summary line still print)");
  option("max-memory", "BYTES",
         "memory the run may use (4G, 512M, ...); work whose estimate exceeds it, or MemAvailable or the\n      "
         "cgroup's limit if smaller, is refused with exit 2 before it starts (docs/cli.md, \"Memory\")");
}

void Options::flag(const std::string& name, const std::string& help) {
  if (!specs_.count(name)) order_.push_back(name);
  specs_[name] = Spec{"", help, "", true, false};
}

void Options::option(const std::string& name, const std::string& metavar, const std::string& help,
                     const std::string& default_value, bool repeatable) {
  if (!specs_.count(name)) order_.push_back(name);
  specs_[name] = Spec{metavar, help, default_value, false, repeatable};
}

void Options::alias(const std::string& old_name, const std::string& name) {
  if (!specs_.count(name)) throw std::logic_error("alias --" + old_name + " of undeclared --" + name);
  aliases_.emplace_back(old_name, name);
}

void Options::positionals(const std::string& metavar, const std::string& help, int min_count, int max_count) {
  pos_metavar_ = metavar, pos_help_ = help, pos_min_ = min_count, pos_max_ = max_count;
}

void Options::output(bool required) {
  has_output_ = true;
  output_required_ = required;
  option("output", "OUT.h5", "output file (written under a temporary name, renamed on success); also -o");
}

bool Options::parse(int argc, char** argv) {
  for (int i = 0; i < argc; ++i) {
    std::string a = argv[i];
    // POSIX shell quoting, so that `command` re-runs as is: safe characters bare, anything else in '...'
    // with each ' written as '\''.
    const bool plain = !a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                                         "0123456789@%+=:,./_-") == std::string::npos;
    std::string q = "'";
    for (char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    command_ += (i ? " " : "") + (plain ? a : q + "'");
  }
  std::vector<std::string> petsc;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    // PETSc's options database (-ksp_type gmres, -log_view, ...): everything after `--` or from the
    // first single-dash option word on (docs/cli.md).
    const bool petsc_word = a.size() > 2 && a[0] == '-' && std::isalpha(static_cast<unsigned char>(a[1])) && a != "-o";
    if (a == "--" || petsc_word) {
      petsc.assign(argv + i + (a == "--"), argv + argc);
      if (!petsc.empty() && !have_petsc())
        throw UsageError("PETSc option '" + petsc.front() + "' given, but this fracfsi was built without PETSc");
      break;
    }
    if (a == "-o" && has_output_) a = "--output";
    if (a.size() > 2 && a.compare(0, 2, "--") == 0) {
      std::string name = a.substr(2), value;
      bool inline_value = false;
      if (auto eq = name.find('='); eq != std::string::npos) {
        value = name.substr(eq + 1), name = name.substr(0, eq), inline_value = true;
      }
      for (const auto& [old_name, new_name] : aliases_)
        if (name == old_name && !specs_.count(name)) {
          std::cerr << tool_ << ": --" << old_name << " is deprecated, use --" << new_name << "\n";
          name = new_name;
          break;
        }
      auto it = specs_.find(name);
      if (it == specs_.end()) throw UsageError("unknown option '--" + name + "'");
      if (it->second.is_flag) {
        if (inline_value) throw UsageError("option '--" + name + "' takes no value");
        values_[name].push_back("1");
        continue;
      }
      if (!inline_value) {
        if (i + 1 >= argc) throw UsageError("option '--" + name + "' needs a value (" + it->second.metavar + ")");
        value = argv[++i];
      }
      if (!it->second.repeatable && values_.count(name))
        throw UsageError("option '--" + name + "' given twice");
      values_[name].push_back(value);
    } else if (a.size() > 1 && a[0] == '-' && !(std::isdigit(static_cast<unsigned char>(a[1])) || a[1] == '.')) {
      throw UsageError("unknown option '" + a + "'");
    } else {
      inputs_.push_back(a);
    }
  }
  set_petsc_args(petsc);
  if (has("help")) {
    std::cout << help_text();
    return false;
  }
  if (has("version")) {
    std::cout << tool_ << " (fracfsi) " << FRACFSI_VERSION << "\n";
    return false;
  }
  if (int(inputs_.size()) < pos_min_)
    throw UsageError("missing input " + pos_metavar_ + " (expected " + std::to_string(pos_min_) + ")");
  if (int(inputs_.size()) > pos_max_)
    throw UsageError("too many inputs: expected at most " + std::to_string(pos_max_) + " " + pos_metavar_);
  if (output_required_ && !has("output")) throw UsageError("missing output: give -o OUT.h5");
  if (has("max-memory")) set_memory_limit(parse_bytes("max-memory", get("max-memory")), "--max-memory");
  return true;
}

std::string Options::canonical(const std::string& name) const {
  if (specs_.count(name)) return name;
  for (const auto& [old_name, new_name] : aliases_)
    if (old_name == name) return new_name;
  return name;
}

bool Options::repeatable(const std::string& name) const {
  const auto it = specs_.find(canonical(name));
  return it != specs_.end() && it->second.repeatable;
}

bool Options::has(const std::string& name) const { return values_.count(name) > 0; }

std::string Options::get(const std::string& name) const {
  auto it = values_.find(name);
  if (it != values_.end()) return it->second.back();
  auto s = specs_.find(name);
  return s == specs_.end() ? "" : s->second.default_value;
}

std::vector<std::string> Options::get_all(const std::string& name) const {
  auto it = values_.find(name);
  if (it != values_.end()) return it->second;
  const std::string d = get(name);
  return d.empty() ? std::vector<std::string>{} : std::vector<std::string>{d};
}

double Options::get_double(const std::string& name) const { return to_double(name, get(name)); }

long Options::get_int(const std::string& name) const {
  const std::string t = get(name);
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(t.c_str(), &end, 10);
  if (t.empty() || end != t.c_str() + t.size()) throw UsageError("option '--" + name + "': expected an integer, got '" + t + "'");
  if (errno == ERANGE)  // no silent clamping to LONG_MAX
    throw UsageError("option '--" + name + "': integer out of range, got '" + t + "'");
  return v;
}

double Options::get_positive(const std::string& name) const {
  const double v = get_double(name);
  if (!(v > 0)) throw UsageError("option '--" + name + "': must be > 0, got '" + get(name) + "'");
  return v;
}

long Options::get_int(const std::string& name, long lo, long hi) const {
  const long v = get_int(name);
  if (v < lo || v > hi)
    throw UsageError("option '--" + name + "': must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                     "], got " + std::to_string(v));
  return v;
}

std::string Options::get_choice(const std::string& name, const std::vector<std::string>& choices) const {
  const std::string v = get(name);
  std::string known;
  for (const auto& c : choices) {
    if (c == v) return v;
    known += (known.empty() ? "" : ", ") + c;
  }
  throw UsageError("option '--" + name + "': unknown value '" + v + "' (one of: " + known + ")");
}

std::vector<double> Options::get_numbers(const std::string& name, int expect) const {
  std::vector<double> out;
  for (const auto& p : split(get(name), ',')) out.push_back(to_double(name, p));
  if (expect > 0 && int(out.size()) != expect)
    throw UsageError("option '--" + name + "': expected " + std::to_string(expect) + " comma-separated numbers, got '" +
                     get(name) + "'");
  return out;
}

std::string default_text(double v) {
  // The shorter of %g and the shortest exact %e: 0.1, 1000, 1e-4, 1e-9, 3e-4.
  const std::string g = format_number(v, 6);
  std::string e = g;
  for (int p = 0; p < 6; ++p) {
    char b[40];
    std::snprintf(b, sizeof b, "%.*e", p, v);
    if (std::strtod(b, nullptr) == std::strtod(g.c_str(), nullptr)) {
      e = b;
      break;
    }
  }
  if (auto at = e.find("e-0"); at != std::string::npos) e.erase(at + 2, 1);
  if (auto at = e.find("e+"); at != std::string::npos) e.erase(at + 1, e[at + 2] == '0' ? 2 : 1);
  return e.size() < g.size() ? e : g;
}

std::string Options::help_text() const {
  std::ostringstream o;
  o << "Usage: " << tool_ << " " << synopsis_ << "\n\n" << purpose_ << "\n\n";
  if (!pos_metavar_.empty()) o << "Inputs:\n  " << pos_metavar_ << "\n      " << pos_help_ << "\n\n";
  o << "Options:\n";
  if (has_output_) o << "  -o, --output OUT.h5\n      " << specs_.at("output").help << "\n";
  for (const auto& name : order_) {
    if (name == "output") continue;
    const Spec& s = specs_.at(name);
    o << "  --" << name << (s.is_flag ? "" : " " + s.metavar) << "\n      " << s.help;
    if (!s.default_value.empty()) o << " (default: " << s.default_value << ")";
    if (s.repeatable) o << " [repeatable]";
    o << "\n";
  }
  if (!epilog_.empty()) o << "\n" << epilog_ << "\n";
  if (!aliases_.empty()) {
    o << "\nDeprecated names (still accepted for one release, with a notice on stderr):\n";
    for (const auto& [old_name, new_name] : aliases_) o << "  --" << old_name << " -> --" << new_name << "\n";
  }
  if (have_petsc())
    o << "\nPETSc options (-ksp_type, -pc_type, -ksp_monitor, -log_view, ...) follow the tool's own options\n"
         "(or `--`) and go to PETSc's options database; they act on the solves whose linear solver is petsc. Under\n"
         "`mpirun -n N` the PETSc solves are distributed, rank 0 writes the output (docs/scale.md).\n";
  o << "\nExit status: 0 success, 1 solver or runtime failure, 2 usage error or bad input.\n";
  return o.str();
}

}  // namespace fracfsi
