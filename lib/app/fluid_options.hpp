// The fluid's command-line options, shared by solve-fluid and fsi-step (docs/cli.md, docs/fluid.md):
// material, boundary conditions on named boundaries, flux planes, fictitious-domain coupling and
// the nonlinear/linear solver settings, mapped to the plain FluidSetup (fluid/fluid_problem.hpp).
// `prefix` names the solver knobs ("" in solve-fluid: --tolerance, --linear-solver; "fluid-" in
// fsi-step: --fluid-tolerance, --fluid-linear-solver, beside the coupling iteration's --tolerance).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "app/options.hpp"
#include "fluid/fluid_problem.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi {

// automatic_coupling (solve-fluid): --coupling defaults to auto, which choose_coupling resolves.
void declare_fluid_options(Options& o, const std::string& prefix = "", bool automatic_coupling = false);
// Reads them for `fluid` (read from `source`): UsageError naming the option, InputError naming an
// unknown boundary. Time stepping (--time-step, --steps) is left to the tool.
FluidSetup fluid_setup_from_options(const Options& o, const Mesh& fluid, const std::string& source,
                                    const std::string& prefix = "");

// --coupling auto (solve-fluid's default; docs/fluid.md "Which coupling"): with --solid, cut when the
// run can take it (no --transfer or --solid-output, no option of the volume coupling, one rank, a
// linear solver that is not distributed, a mesh of parallelogram / parallelepiped cells), else the
// paper's augmented coupling. Sets coupling.kind; returns the model decision (what, choice naming
// why), empty unless auto was resolved with --solid. (fluid_setup_from_options reads auto as augmented.)
std::pair<std::string, std::string> choose_coupling(const Options& o, const Mesh& fluid, const FluidParameters& prm,
                                                    CouplingParameters& coupling);

// "a,b" "c" -> {a, b, c} for repeatable NAME[,NAME...] options.
std::vector<std::string> name_list(const Options& o, const std::string& option);

}  // namespace fracfsi
