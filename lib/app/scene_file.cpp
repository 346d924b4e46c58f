#include "app/scene_file.hpp"

#include <algorithm>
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

std::vector<std::string> expand_scene_arguments(int argc, char** argv, const Options& opts) {
  std::vector<std::string> args(argv, argv + argc);
  std::string scene, load_text;
  double load = 0;
  std::set<std::string> given;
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
