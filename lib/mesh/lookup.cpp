#include "mesh/lookup.hpp"

#include <map>

#include "base/error.hpp"

namespace fracfsi {

namespace {

const std::vector<Index>& lookup(const std::map<std::string, std::vector<Index>>& sets, const std::string& name,
                                 const std::string& context, const char* what) {
  auto it = sets.find(name);
  if (it != sets.end()) return it->second;
  std::string known;
  for (const auto& [n, ids] : sets) known += (known.empty() ? "" : ", ") + n;
  throw InputError((context.empty() ? "" : context + ": ") + "unknown " + what + " '" + name +
                   "' (known: " + (known.empty() ? "none" : known) + ")");
}

}  // namespace

const std::vector<Index>& boundary_facets(const Mesh& m, const std::string& name, const std::string& context) {
  return lookup(m.boundaries, name, context, "boundary");
}

const std::vector<Index>& region_cells(const Mesh& m, const std::string& name, const std::string& context) {
  return lookup(m.regions, name, context, "region");
}

}  // namespace fracfsi
