#include "app/scene_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <set>
#include <stdexcept>

#include "base/error.hpp"
#include "base/format.hpp"

#ifdef FRACFSI_HAVE_TOML11
#include <toml.hpp>
#endif

namespace fracfsi {

#ifdef FRACFSI_HAVE_TOML11
namespace {

std::string number_text(double v) { return format_number(v, 17); }

struct Reader {
  std::string path;
  toml::value root;

  [[noreturn]] void bad(const std::string& where, const std::string& what) const {
    throw InputError(path + ": [" + where + "]: " + what + " (docs/scene-file.md)");
  }
  const toml::value* find(const std::string& section, const std::string& key = "") const {
    const toml::value* t = &root;
    std::string rest = section;
    while (!rest.empty()) {
      const auto dot = rest.find('.');
      const std::string k = rest.substr(0, dot);
      rest = dot == std::string::npos ? "" : rest.substr(dot + 1);
      if (!t->is_table() || !t->as_table().count(k)) return nullptr;
      t = &t->as_table().at(k);
    }
    if (key.empty()) return t;
    if (!t->is_table() || !t->as_table().count(key)) return nullptr;
    return &t->as_table().at(key);
  }
  // A scalar as option text: numbers printed exactly, strings as they are.
  std::string scalar(const toml::value& v, const std::string& where) const {
    if (v.is_integer()) return std::to_string(v.as_integer());
    if (v.is_floating()) return number_text(v.as_floating());
    if (v.is_string()) return v.as_string().str;
    if (v.is_boolean()) return v.as_boolean() ? "yes" : "no";
    bad(where, "expected a number or a string");
  }
  double number(const toml::value& v, const std::string& where) const {
    if (v.is_integer()) return double(v.as_integer());
    if (v.is_floating()) return v.as_floating();
    bad(where, "expected a number");
  }
  // The entries of a table in the file's order (toml11 keeps them in a hash map).
  std::vector<std::pair<std::string, const toml::value*>> entries(const std::string& section) const {
    std::vector<std::pair<std::string, const toml::value*>> out;
    const toml::value* t = find(section);
    if (!t) return out;
    if (!t->is_table()) bad(section, "expected a table");
    for (const auto& [k, v] : t->as_table()) out.emplace_back(k, &v);
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
      const auto la = a.second->location().line(), lb = b.second->location().line();
      return la != lb ? la < lb : a.first < b.first;
    });
    return out;
  }
  // [a, "free", b] -> "a,free,b" (scaled by `factor` for load factors).
  std::string vector_text(const toml::value& v, const std::string& where, bool free_ok, double factor = 1) const {
    if (!v.is_array()) bad(where, "expected a list of numbers");
    std::string s;
    for (const auto& x : v.as_array()) {
      if (!s.empty()) s += ",";
      if (x.is_string() && free_ok && x.as_string().str == "free") s += "free";
      else s += factor == 1 ? scalar(x, where) : number_text(factor * number(x, where));
    }
    return s;
  }
  std::string name_list(const toml::value& v, const std::string& where) const {
    if (!v.is_array()) bad(where, "expected a list of names");
    std::string s;
    for (const auto& x : v.as_array()) {
      if (!x.is_string()) bad(where, "expected a list of names");
      s += (s.empty() ? "" : ",") + x.as_string().str;
    }
    return s;
  }
};


// The schema (docs/scene-file.md): section -> key -> kind. The one validator of scene files: fsi-step
// --scene-file applies it, and scripts/scene_to_make.py --check calls fsi-step --scene-file F --check.
enum class Kind { Num, Int, Str, Names, Nums, Table };
struct KeySpec {
  const char* key;
  Kind kind;
};
struct SectionSpec {
  const char* section;
  std::vector<KeySpec> keys;  // empty with passthrough: any scalar ([make])
  bool passthrough = false;
};
const std::vector<SectionSpec>& schema() {
  static const std::vector<SectionSpec> s = {
      {"scene", {{"name", Kind::Str}, {"pipeline", Kind::Str}, {"description", Kind::Str}, {"dim", Kind::Int}}},
      {"geometry", {{"kind", Kind::Str}, {"box", Kind::Nums}, {"aperture", Kind::Num}, {"intersection_x", Kind::Num},
                    {"branch_angles", Kind::Nums}, {"fracture", Kind::Table}}},
      {"geometry.fracture", {{"size", Kind::Nums}, {"grid", Kind::Nums}, {"roughness_std", Kind::Num},
                             {"transition_length", Kind::Num}, {"mismatch_length", Kind::Num},
                             {"fractal_dimension", Kind::Num}, {"anisotropy", Kind::Num}, {"seed", Kind::Int}}},
      {"materials", {{"solid", Kind::Table}, {"fluid", Kind::Table}}},
      {"materials.solid", {{"young", Kind::Num}, {"poisson", Kind::Num}}},
      {"materials.fluid", {{"density", Kind::Num}, {"viscosity", Kind::Num}}},
      {"solid", {{"model", Kind::Str}, {"rigid_below", Kind::Num}, {"displace", Kind::Table}, {"traction", Kind::Table}}},
      {"contact", {{"model", Kind::Str}, {"pairs", Kind::Names}, {"search_distance", Kind::Num}}},
      {"fluid", {{"model", Kind::Str}, {"stokes_below", Kind::Num}, {"channel_width", Kind::Num}, {"no_slip", Kind::Names},
                 {"free_slip", Kind::Names}, {"pressure", Kind::Table}, {"velocity", Kind::Table},
                 {"linear_solver", Kind::Str}}},
      {"coupling", {{"kind", Kind::Str}, {"relative_penalty", Kind::Num}, {"threshold", Kind::Num},
                    {"solid_stabilization", Kind::Str}, {"solid_reaction_penalty", Kind::Num}, {"indicator", Kind::Str},
                    {"tolerance", Kind::Num}, {"max_iterations", Kind::Int}, {"penalty", Kind::Num},
                    {"indicator_threshold", Kind::Num}}},  // the last two: old keys
      {"load", {{"steps", Kind::Int}, {"closure", Kind::Num}, {"time_step", Kind::Num}, {"displace", Kind::Table}}},
      {"resolution", {{"h_fracture", Kind::Num}, {"h_far", Kind::Num}, {"h_fluid", Kind::Num}, {"fluid_cells", Kind::Nums},
                      {"levels", Kind::Int}, {"refine_threshold", Kind::Num}}},
      {"make", {}, true},
  };
  return s;
}
const SectionSpec* section_spec(const std::string& name) {
  for (const auto& s : schema())
    if (name == s.section) return &s;
  return nullptr;
}
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> d(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = d[0];
    d[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return d[b.size()];
}
// " (did you mean 'x'?)" for the nearest known name within 2 edits (or 1/3 of its length), else "".
std::string suggestion(const std::string& name, const std::vector<std::string>& known) {
  std::string best;
  std::size_t bd = std::max<std::size_t>(2, name.size() / 3) + 1;
  for (const auto& k : known) {
    const std::size_t e = edit_distance(name, k);
    if (e < bd) bd = e, best = k;
  }
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}
std::string at_line(const toml::value& v) {
  const auto l = v.location().line();
  return l > 0 ? " (line " + std::to_string(l) + ")" : "";
}
bool is_num(const toml::value& v) { return v.is_integer() || v.is_floating(); }
double num_of(const toml::value& v) { return v.is_integer() ? double(v.as_integer()) : v.as_floating(); }
// toml11 reads a number beyond double's range (1e400) as +-DBL_MAX or inf: both are not a value.
bool finite_num(double x) { return std::abs(x) < std::numeric_limits<double>::max(); }

struct Validator {
  std::string path;
  [[noreturn]] void fail(const std::string& what, const toml::value* v = nullptr) const {
    throw InputError(path + ": " + what + (v ? at_line(*v) : std::string()) + " (docs/scene-file.md)");
  }
  void table(const toml::value& t, const SectionSpec& spec) const {
    for (const auto& [k, v] : t.as_table()) {
      const std::string where = "[" + std::string(spec.section) + "] " + k;
      if (spec.passthrough) {
        if (v.is_table() || v.is_array()) fail(where + ": expected a number or a string", &v);
        continue;
      }
      const KeySpec* ks = nullptr;
      std::vector<std::string> known;
      for (const auto& c : spec.keys) {
        known.push_back(c.key);
        if (k == c.key) ks = &c;
      }
      if (!ks) {
        std::string list;
        for (const auto& n : known) list += (list.empty() ? "" : ", ") + n;
        fail("[" + std::string(spec.section) + "] unknown key '" + k + "'" + suggestion(k, known) + " (known: " + list + ")", &v);
      }
      bool ok = false;
      switch (ks->kind) {
        case Kind::Num: ok = is_num(v); break;
        case Kind::Int: ok = v.is_integer(); break;
        case Kind::Str: ok = v.is_string(); break;
        case Kind::Names:
          ok = v.is_array();
          if (ok) for (const auto& x : v.as_array()) ok = ok && x.is_string();
          break;
        case Kind::Nums:
          ok = v.is_array();
          if (ok) for (const auto& x : v.as_array()) ok = ok && is_num(x);
          break;
        case Kind::Table: ok = v.is_table(); break;
      }
      static const char* expect[] = {"a number", "an integer", "a string", "a list of strings", "a list of numbers", "a table"};
      if (!ok) fail(where + ": expected " + expect[int(ks->kind)], &v);
      if (ks->kind == Kind::Num && !finite_num(num_of(v))) fail(where + ": expected a finite number (out of the range of a double?)", &v);
      if (ks->kind == Kind::Nums)
        for (const auto& x : v.as_array())
          if (!finite_num(num_of(x))) fail(where + ": expected finite numbers", &x);
      if (ks->kind == Kind::Table)
        if (const SectionSpec* sub = section_spec(std::string(spec.section) + "." + k)) table(v, *sub);
    }
  }
  const toml::value* get(const toml::value& root, const std::string& a, const std::string& b) const {
    if (!root.as_table().count(a) || !root.as_table().at(a).is_table()) return nullptr;
    const auto& t = root.as_table().at(a).as_table();
    return t.count(b) ? &t.at(b) : nullptr;
  }
  void range(const toml::value& root, const std::string& sec, const std::string& key, double lo, double hi,
             bool lo_open, bool hi_open, const std::string& expected) const {
    const auto dot = sec.find('.');
    const toml::value* t = get(root, sec.substr(0, dot), sec.substr(dot + 1));
    if (!t || !t->is_table() || !t->as_table().count(key)) return;
    const toml::value& v = t->as_table().at(key);
    const double x = num_of(v);
    if ((lo_open ? !(x > lo) : !(x >= lo)) || (hi_open ? !(x < hi) : !(x <= hi)))
      fail("[" + sec + "] " + key + ": expected " + expected + ", got " + number_text(x), &v);
  }
  void check(const toml::value& root) const {
    if (!root.is_table()) fail("expected a TOML table");
    std::vector<std::string> sections;
    for (const auto& s : schema())
      if (!std::strchr(s.section, '.')) sections.push_back(s.section);
    for (const auto& [sec, t] : root.as_table()) {
      const SectionSpec* spec = std::strchr(sec.c_str(), '.') ? nullptr : section_spec(sec);
      if (!spec) {
        std::string list;
        for (const auto& n : sections) list += (list.empty() ? "" : ", ") + n;
        fail("unknown section [" + sec + "]" + suggestion(sec, sections) + " (known: " + list + ")", &t);
      }
      if (!t.is_table()) fail("'" + sec + "' must be a section [" + sec + "]", &t);
      table(t, *spec);
    }
    const toml::value* name = get(root, "scene", "name");
    const toml::value* pipeline = get(root, "scene", "pipeline");
    if (!root.as_table().count("scene")) fail("missing section [scene] (with name and pipeline)");
    if (!name || !pipeline) fail("[scene] needs name and pipeline");
    const std::string pl = pipeline->as_string().str;
    if (pl != "rough3" && pl != "benchmark2d" && pl != "benchmark3d")
      fail("[scene] pipeline: expected rough3 or benchmark2d or benchmark3d, got '" + pl + "'", pipeline);
    long dim = pl == "benchmark2d" ? 2 : 3;
    if (const toml::value* d = get(root, "scene", "dim")) {
      dim = long(d->as_integer());
      if (dim != 2 && dim != 3) fail("[scene] dim: expected 2 or 3", d);
    }
    const char* models[][2] = {{"solid", "auto | elastic | rigid"}, {"contact", "auto | none"},
                               {"fluid", "auto | stokes | navier-stokes"}};
    for (const auto& m : models)
      if (const toml::value* v = get(root, m[0], "model")) {
        const std::string s = v->as_string().str, allowed = std::string(" ") + m[1] + " ";
        if (s.find(' ') != std::string::npos || s.find('|') != std::string::npos ||
            allowed.find(" " + s + " ") == std::string::npos)
          fail("[" + std::string(m[0]) + "] model: expected " + m[1] + ", got '" + s + "'", v);
      }
    const char* vectors[][2] = {{"solid", "displace"}, {"solid", "traction"}, {"load", "displace"}, {"fluid", "velocity"}};
    for (const auto& sv : vectors) {
      const toml::value* t = get(root, sv[0], sv[1]);
      if (!t) continue;
      const bool free_ok = std::string(sv[1]) == "displace";
      for (const auto& [n, v] : t->as_table()) {
        bool ok = v.is_array() && long(v.as_array().size()) == dim;
        if (ok)
          for (const auto& x : v.as_array())
            ok = ok && ((is_num(x) && finite_num(num_of(x))) || (free_ok && x.is_string() && x.as_string().str == "free"));
        if (!ok)
          fail("[" + std::string(sv[0]) + "." + sv[1] + "] " + n + ": expected " + std::to_string(dim) + " numbers" +
                   (free_ok ? " or \"free\"" : ""), &v);
      }
    }
    if (const toml::value* t = get(root, "fluid", "pressure"))
      for (const auto& [n, v] : t->as_table())
        if (!is_num(v) || !finite_num(num_of(v))) fail("[fluid.pressure] " + n + ": expected a number (Pa)", &v);
    if (const toml::value* p = get(root, "contact", "pairs"))
      for (const auto& x : p->as_array()) {
        const std::string s = x.as_string().str;
        const auto c = s.find(':');
        if (c == std::string::npos || c == 0 || c + 1 == s.size() || s.find(':', c + 1) != std::string::npos)
          fail("[contact] pairs: expected MORTAR:NONMORTAR, got '" + s + "'", &x);
      }
    const char* old_keys[][3] = {{"coupling", "penalty", "relative_penalty"}, {"coupling", "indicator_threshold", "threshold"}};
    for (const auto& k : old_keys)
      if (get(root, k[0], k[1]) && get(root, k[0], k[2]))
        fail("[" + std::string(k[0]) + "] has both " + k[2] + " and its old name " + k[1], get(root, k[0], k[1]));
    // Physical ranges (the tools' own checks, here with the file's line).
    constexpr double inf = std::numeric_limits<double>::infinity();
    range(root, "materials.solid", "young", 0, inf, true, true, "a positive finite number (Pa)");
    range(root, "materials.solid", "poisson", -1, 0.5, true, true, "a number in (-1, 0.5)");
    range(root, "materials.fluid", "density", 0, inf, true, true, "a positive finite number (kg/m^3)");
    range(root, "materials.fluid", "viscosity", 0, inf, true, true, "a positive finite number (Pa s)");
  }
};
}  // namespace

bool scene_files_supported() { return true; }

std::vector<std::pair<std::string, std::string>> scene_fsi_step_options(const std::string& path, double load) {
  Reader r;
  r.path = path;
  if (!std::ifstream(path)) throw InputError(path + ": cannot open the scene file");
  try {
    r.root = toml::parse(path);
  } catch (const std::exception& e) {
    std::string msg = e.what();
    const auto nl = msg.find('\n');
    throw InputError(path + ": not valid TOML: " + msg.substr(0, nl));
  }
  Validator{path}.check(r.root);
  std::vector<std::pair<std::string, std::string>> o;
  for (const auto& [name, v] : r.entries("solid.displace"))
    o.emplace_back("displace", name + "=" + r.vector_text(*v, "solid.displace " + name, true));
  for (const auto& [name, v] : r.entries("solid.traction"))
    o.emplace_back("traction", name + "=" + r.vector_text(*v, "solid.traction " + name, false));
  if (const auto* p = r.find("contact", "pairs")) {
    if (!p->is_array()) r.bad("contact", "pairs: expected a list of MORTAR:NONMORTAR");
    for (const auto& x : p->as_array()) o.emplace_back("contact", r.scalar(x, "contact"));
  }
  for (const auto& [name, v] : r.entries("fluid.pressure"))
    o.emplace_back("pressure", name + "=" + number_text(r.number(*v, "fluid.pressure " + name)));
  for (const auto& [name, v] : r.entries("fluid.velocity"))
    o.emplace_back("velocity", name + "=" + r.vector_text(*v, "fluid.velocity " + name, false));
  if (const auto* v = r.find("fluid", "no_slip")) o.emplace_back("no-slip", r.name_list(*v, "fluid no_slip"));
  if (const auto* v = r.find("fluid", "free_slip")) o.emplace_back("free-slip", r.name_list(*v, "fluid free_slip"));
  for (const auto& [name, v] : r.entries("load.displace"))
    o.emplace_back("displace", name + "=" + r.vector_text(*v, "load.displace " + name, true, load));
  // Scalars: (section, key, option).
  const char* scalars[][3] = {
      {"materials.solid", "young", "young"},          {"materials.solid", "poisson", "poisson"},
      {"materials.fluid", "density", "density"},      {"materials.fluid", "viscosity", "viscosity"},
      {"fluid", "model", "flow"},                     {"fluid", "stokes_below", "stokes-below"},
      {"fluid", "linear_solver", "fluid-linear-solver"}, {"solid", "model", "model-solid"},
      {"solid", "rigid_below", "rigid-below"},        {"contact", "model", "model-contact"},
      {"contact", "search_distance", "contact-search-distance"}, {"coupling", "kind", "coupling"},
      {"coupling", "relative_penalty", "relative-penalty"}, {"coupling", "threshold", "coupling-threshold"},
      {"coupling", "solid_stabilization", "solid-stabilization"},
      {"coupling", "solid_reaction_penalty", "solid-reaction-penalty"}, {"coupling", "tolerance", "tolerance"},
      {"coupling", "max_iterations", "max-iterations"}, {"load", "time_step", "time-step"}};
  for (const auto& s : scalars)
    if (const auto* v = r.find(s[0], s[1])) o.emplace_back(s[2], r.scalar(*v, std::string(s[0]) + " " + s[1]));
  // Old keys, kept for one release (docs/scene-file.md): (section, old key, new key, option).
  const char* old_keys[][4] = {{"coupling", "penalty", "relative_penalty", "relative-penalty"},
                               {"coupling", "indicator_threshold", "threshold", "coupling-threshold"}};
  for (const auto& k : old_keys)
    if (const auto* v = r.find(k[0], k[1])) {
      std::cerr << "fsi-step: " << path << ": [" << k[0] << "] " << k[1] << " is deprecated, use " << k[2] << "\n";
      o.emplace_back(k[3], r.scalar(*v, std::string(k[0]) + " " + k[1]));
    }
  const toml::value* w = r.find("fluid", "channel_width");
  if (!w) w = r.find("geometry", "aperture");
  if (w) o.emplace_back("channel-width", number_text(r.number(*w, "geometry aperture")));
  return o;
}

#else

bool scene_files_supported() { return false; }

std::vector<std::pair<std::string, std::string>> scene_fsi_step_options(const std::string&, double) {
  throw UsageError("option '--scene-file': this build has no TOML reader (install libtoml11-dev and rebuild; or take the "
                   "scene through the pipelines, docs/scene-file.md)");
}

#endif

namespace {
// The value of --scene-file (or an alias) and of --load on the command line.
void scene_and_load(const std::vector<std::string>& args, const Options& opts, std::string& scene,
                    std::string& load_text, std::set<std::string>& given) {
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) != 0) continue;
    const auto eq = a.find('=');
    const std::string name = opts.canonical(a.substr(2, eq == std::string::npos ? std::string::npos : eq - 2));
    given.insert(name);
    const bool inline_value = eq != std::string::npos;
    const std::string value = inline_value ? a.substr(eq + 1) : (i + 1 < args.size() ? args[i + 1] : "");
    if (name == "scene-file") scene = value;
    if (name == "load") load_text = value;
  }
}
}  // namespace

std::string scene_file_argument(int argc, char** argv, const Options& opts) {
  std::string scene, load_text;
  std::set<std::string> given;
  scene_and_load(std::vector<std::string>(argv, argv + argc), opts, scene, load_text, given);
  return scene;
}

std::vector<std::string> expand_scene_arguments(int argc, char** argv, const Options& opts) {
  std::vector<std::string> args(argv, argv + argc);
  std::string scene, load_text;
  double load = 0;
  std::set<std::string> given;
  scene_and_load(args, opts, scene, load_text, given);
  if (scene.empty()) return args;
  if (!load_text.empty()) {
    try {
      std::size_t used = 0;
      load = std::stod(load_text, &used);
      if (used != load_text.size()) throw std::invalid_argument(load_text);
    } catch (...) {
      throw UsageError("option '--load': expected a number, got '" + load_text + "'");
    }
  }
  std::vector<std::string> out{args[0]};
  for (const auto& [name, value] : scene_fsi_step_options(scene, load)) {
    const bool rep = opts.repeatable(name);
    if (!rep && given.count(name)) continue;
    if (name == "flow" && given.count("stokes")) continue;
    if (name == "model-solid" && given.count("rigid")) continue;
    out.push_back("--" + name + "=" + value);
  }
  out.insert(out.end(), args.begin() + 1, args.end());
  return out;
}

}  // namespace fracfsi
