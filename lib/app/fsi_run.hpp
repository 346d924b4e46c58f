// fsi-step's options and its messages (tools/fsi-step.cpp tells the step in order): the coupling
// iteration's parameters, the failure of a step that does not converge, and the summary line.
// The solid's and the fluid's own options are app/solid_options.hpp and app/fluid_options.hpp.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "app/options.hpp"
#include "fsi/staggered_solver.hpp"

namespace fracfsi {

// Every fsi-step option: the coupling's, the solid's (--contact-*), the fluid's (--fluid-*), the models'.
void declare_fsi_step_options(Options& o);
// --tolerance, --max-iterations, --load, --relaxation, --time-step, --dry, --fluid-follows-solid.
StaggeredParameters staggered_parameters_from_options(const Options& o);
// --flow reynolds: the fracture surfaces of s.pairs' non-mortar boundaries with their axis sides and the
// boundary conditions (--pressure, --no-slip: no flow, --viscosity, --density, --closed-aperture,
// --fluid-linear-solver). UsageError for --fluid-mesh, --time-step, --dry, a rigid solid or no pairs;
// InputError naming `source` for an unknown boundary or a 2D solid.
std::unique_ptr<ReynoldsCoupling> reynolds_coupling_from_options(const Options& o, const Mesh& solid,
                                                                  const solid::SolidSetup& s, bool rigid,
                                                                  const std::string& source);
// STATE_OUT.h5 -> STATE_OUT.unconverged.h5: where a failed step keeps its last iterate.
std::string unconverged_path(const std::string& out);
// Why a step failed: diverging (the solid's steps grew over the last iterations) or merely slow.
std::string coupling_failure(const std::vector<CouplingIterate>& history, int max_iterations,
                             const std::string& kept_in);
// "step N: K coupling iterations, Q[right] = ..., main: aperture ... m, contact ..., fluid force (...) N".
std::string fsi_step_summary(const StaggeredSolver& step, bool with_fluid);

}  // namespace fracfsi
