#include "solid/mortar_pairs.hpp"

#include "base/error.hpp"
#include "io/mesh_io.hpp"

namespace fracfsi::solid {

std::vector<MortarOperator> assemble_contact_operators(const Mesh& mesh, const std::vector<ContactPair>& pairs,
                                                       const std::string& source, double search_distance) {
  std::vector<MortarOperator> ops;
  for (const ContactPair& p : pairs) {
    boundary_facets(mesh, p.mortar, source);
    boundary_facets(mesh, p.nonmortar, source);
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
