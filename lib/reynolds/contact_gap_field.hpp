// Aperture fields for the Reynolds model, route (b) of docs/reynolds.md: a solve-contact output or an
// fsi-step state (3D solid mesh with the point fields gap, the deformed normal gap at the non-mortar
// nodes, 0 at active ones, and displacement). The fracture of each contact pair is its non-mortar
// boundary in the deformed configuration, aperture max(gap, 0); several pairs are merged at shared
// (coincident) nodes (reynolds/fracture_network.hpp).
#pragma once

#include <string>
#include <vector>

#include "reynolds/fracture_surface.hpp"

namespace fracfsi {

// The non-mortar boundary `nonmortar` of `solid` (triangle or quadrilateral facets, split) as a
// surface of its own nodes at x + u, aperture max(gap, 0); its rim edges (edges of one facet) are
// the boundary "rim". With `constrained` (the state's point field: 1 where the node carries a contact
// row), the other nodes (rim nodes projecting only partly, nodes without a projection: gap 0 there is
// not contact) take the mean aperture of their defined neighbours, front by front. InputError naming
// `source` for a 2D mesh, an unknown boundary or a surface without a defined node.
FractureSurface gap_surface(const Mesh& solid, const Eigen::VectorXd& gap, const Eigen::MatrixXd& displacement,
                            const std::string& nonmortar, const std::string& source,
                            const Eigen::VectorXd& constrained = {});

// The contact pairs "MORTAR:NONMORTAR" of a solve-contact/fsi-step file: the names under
// /results/contact_force. InputError naming the file when there are none.
std::vector<std::string> contact_pairs_of(const std::string& path);

// Every pair's non-mortar surface, merged (tolerance 1e-9 of the mesh size); boundaries
// "<nonmortar>_rim". InputError naming the file/dataset for a missing gap or displacement field.
FractureSurface read_contact_gap(const std::string& path, const std::vector<std::string>& pairs);

// The same from the solid's nodal fields (fsi-step --flow reynolds, every coupling iteration): the
// deformed normal gap, `active` (1 in contact; empty: none) and `constrained` (empty: every gap
// defined). Active nodes and gaps within 1e-9 of the largest (the contact solve's tolerance) are
// contact.
FractureSurface contact_gap_surface(const Mesh& solid, Eigen::VectorXd gap, const Eigen::VectorXd& active,
                                    const Eigen::VectorXd& constrained, const Eigen::MatrixXd& displacement,
                                    const std::vector<std::string>& nonmortars, const std::string& source);

}  // namespace fracfsi
