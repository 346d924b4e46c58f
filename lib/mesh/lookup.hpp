// The named sets of a Mesh by name, with one error for a missing name:
//   InputError "[CONTEXT: ]unknown boundary 'X' (known: a, b, c)"   (likewise "region").
// CONTEXT names where the name came from (a file, an option, "non-mortar side"); empty: none.
#pragma once

#include <string>
#include <vector>

#include "mesh/mesh.hpp"

namespace fracfsi {

// Global facet ids of the named boundary.
const std::vector<Index>& boundary_facets(const Mesh& m, const std::string& name, const std::string& context = "");
// Global cell ids of the named region.
const std::vector<Index>& region_cells(const Mesh& m, const std::string& name, const std::string& context = "");

}  // namespace fracfsi
