// solve-reynolds's options (docs/reynolds.md, docs/cli.md): the fluid's viscosity, the boundary
// conditions in solve-fluid's vocabulary (--pressure NAME=P; --no-slip NAME[,NAME...] is no flow,
// as is every boundary not named), the contact aperture, the linear solver and the scenes' layouts
// (rough3, benchmark2d, benchmark3d), mapped to the plain structs of reynolds/.
#pragma once

#include <string>

#include "app/options.hpp"
#include "reynolds/benchmark_network.hpp"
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

// --scene: "" (none), rough3, benchmark2d or benchmark3d; UsageError for another name, or a layout
// option without --scene or for the other scenes.
std::string reynolds_scene(const Options& o);

// --scene rough3 and its layout (--size LX,LY,LZ, --intersection-x, --branch-angles,
// --surface-origin; surf2solid's names and defaults); false for no or another scene.
bool rough3_network_from_options(const Options& o, Rough3NetworkParams& p);

// --scene benchmark2d|benchmark3d and their layout (--size L,H / L,W,H, --aperture,
// --intersection-x, --branch-angles; surf2solid's defaults); false for no or another scene.
bool benchmark_network_from_options(const Options& o, BenchmarkNetworkParams& p);

}  // namespace fracfsi
