// The fluid's command-line options, shared by solve-fluid and fsi-step (docs/cli.md, docs/fluid.md):
// material, boundary conditions on named boundaries, flux planes, fictitious-domain coupling and
// the nonlinear/linear solver settings. `prefix` names the solver options ("" in solve-fluid:
// --tolerance; "fluid-" in fsi-step, where --tolerance is the coupling iteration's).
#pragma once

#include <string>
#include <vector>

#include "app/options.hpp"
#include "fluid/diagnostics.hpp"
#include "fluid/fluid_problem.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi {

struct FluidSetup {
  FluidParameters prm;
  FluidBoundaryConditions bc;
  std::vector<FluxPlane> planes;
  CouplingKind coupling = CouplingKind::Augmented;
  double penalty = 1e-4;    // relative eps (eq_coupling_weak)
  double threshold = 0.1;   // eq_indicator t
};

void declare_fluid_options(Options& o, const std::string& prefix = "");
// Reads them for `fluid` (read from `source`): UsageError naming the option, InputError naming an
// unknown boundary. Time stepping (--time-step, --steps) is left to the tool.
FluidSetup fluid_setup_from_options(const Options& o, const Mesh& fluid, const std::string& source,
                                    const std::string& prefix = "");

// "a,b" "c" -> {a, b, c} for repeatable NAME[,NAME...] options.
std::vector<std::string> name_list(const Options& o, const std::string& option);

}  // namespace fracfsi
