// The fluid's command-line options, shared by solve-fluid and fsi-step (docs/cli.md, docs/fluid.md):
// material, boundary conditions on named boundaries, flux planes, fictitious-domain coupling and
// the nonlinear/linear solver settings, mapped to the plain FluidSetup (fluid/fluid_problem.hpp).
// `prefix` names the solver knobs ("" in solve-fluid: --tolerance, --linear-solver; "fluid-" in
// fsi-step: --fluid-tolerance, --fluid-linear-solver, beside the coupling iteration's --tolerance).
#pragma once

#include <string>
#include <vector>

#include "app/options.hpp"
#include "fluid/fluid_problem.hpp"
#include "mesh/mesh.hpp"

namespace fracfsi {

void declare_fluid_options(Options& o, const std::string& prefix = "");
// Reads them for `fluid` (read from `source`): UsageError naming the option, InputError naming an
// unknown boundary. Time stepping (--time-step, --steps) is left to the tool.
FluidSetup fluid_setup_from_options(const Options& o, const Mesh& fluid, const std::string& source,
                                    const std::string& prefix = "");

// "a,b" "c" -> {a, b, c} for repeatable NAME[,NAME...] options.
std::vector<std::string> name_list(const Options& o, const std::string& option);

}  // namespace fracfsi
