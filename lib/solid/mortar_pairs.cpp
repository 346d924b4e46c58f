#include "solid/mortar_pairs.hpp"

#include <map>

#include "base/error.hpp"
#include "io/mesh_io.hpp"

namespace fracfsi::solid {

// Each contact surface once: a pair given twice (also as b:a), or two pairs sharing boundary
// facets, would constrain the same nodes twice and halve the pressures.
void check_contact_pairs(const Mesh& mesh, const std::vector<ContactPair>& pairs) {
  std::map<Index, std::size_t> owner;  // boundary facet -> first pair using it
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    for (std::size_t q = 0; q < p; ++q) {
      const bool same = pairs[p].mortar == pairs[q].mortar && pairs[p].nonmortar == pairs[q].nonmortar;
      const bool swapped = pairs[p].mortar == pairs[q].nonmortar && pairs[p].nonmortar == pairs[q].mortar;
      if (same || swapped)
        throw UsageError("option '--contact': pair '" + pairs[p].name() + "' repeats '" + pairs[q].name() +
                         "'; give each contact once");
    }
    for (const std::string* side : {&pairs[p].mortar, &pairs[p].nonmortar}) {
      const auto it = mesh.boundaries.find(*side);
      if (it == mesh.boundaries.end()) continue;
      for (Index f : it->second) {
        const auto [o, fresh] = owner.emplace(f, p);
        if (!fresh && o->second != p)
          throw UsageError("option '--contact': pairs '" + pairs[o->second].name() + "' and '" + pairs[p].name() +
                           "' share boundary facets; give each contact surface to one pair");
      }
    }
  }
}

std::vector<MortarOperator> assemble_contact_operators(const Mesh& mesh, const std::vector<ContactPair>& pairs,
                                                       const std::string& source, double search_distance) {
  for (const ContactPair& p : pairs) {
    boundary_facets(mesh, p.mortar, source);
    boundary_facets(mesh, p.nonmortar, source);
  }
  check_contact_pairs(mesh, pairs);
  std::vector<MortarOperator> ops;
  for (const ContactPair& p : pairs) {
    MortarOptions opt;
    opt.mortar_boundary = p.mortar;
    opt.nonmortar_boundary = p.nonmortar;
    opt.search_distance = search_distance;
    try {
      ops.push_back(assemble_mortar(mesh, mesh, opt));
    } catch (const InputError& e) {
      throw InputError("contact pair '" + p.name() + "': " + e.what());
    } catch (const SolverError& e) {
      throw SolverError("contact pair '" + p.name() + "': " + e.what());
    }
  }
  return ops;
}

}  // namespace fracfsi::solid
