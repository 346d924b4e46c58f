// solve-reynolds's options (docs/reynolds.md, docs/cli.md): the fluid's viscosity, the boundary
// conditions in solve-fluid's vocabulary (--pressure NAME=P; --no-slip NAME[,NAME...] is no flow,
// as is every boundary not named), the contact aperture and the linear solver, mapped to the plain
// structs of reynolds/reynolds_problem.hpp.
#pragma once

#include <string>

#include "app/options.hpp"
#include "reynolds/reynolds_problem.hpp"
#include "reynolds/rough3_network.hpp"

namespace fracfsi {

void declare_reynolds_options(Options& o);

struct ReynoldsSetup {
  ReynoldsParameters prm;
  ReynoldsBoundaryConditions bc;
};

// UsageError naming the option; InputError naming an unknown boundary of `surface` (read from `source`).
// `prefix` names the linear solver's option (fsi-step: "fluid-", --fluid-linear-solver).
ReynoldsSetup reynolds_setup_from_options(const Options& o, const Mesh& surface, const std::string& source,
                                          const std::string& prefix = "");

// --scene rough3 and its layout (--size LX,LY,LZ, --intersection-x, --branch-angles,
// --surface-origin; surf2solid's names and defaults); false without --scene.
bool rough3_network_from_options(const Options& o, Rough3NetworkParams& p);

}  // namespace fracfsi
