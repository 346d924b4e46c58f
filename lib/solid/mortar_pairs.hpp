// The mortar operator T_C of every contact pair from the surface transfer (transfer/mortar.hpp,
// dual multipliers: D diagonal), both sides in the one multibody mesh.
#pragma once

#include <vector>

#include "mesh/mesh.hpp"
#include "solid/contact_constraints.hpp"
#include "transfer/mortar.hpp"

namespace fracfsi::solid {

// InputError naming `source` for unknown boundaries; errors of the projection name the pair.
// UsageError naming --contact when a pair repeats another (also as b:a) or two pairs share
// boundary facets: each contact surface once.
void check_contact_pairs(const Mesh& mesh, const std::vector<ContactPair>& pairs);

std::vector<MortarOperator> assemble_contact_operators(const Mesh& mesh, const std::vector<ContactPair>& pairs,
                                                       const std::string& source, double search_distance = -1);

}  // namespace fracfsi::solid
