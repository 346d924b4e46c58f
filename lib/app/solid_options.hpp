// The solid's command-line options, shared by solve-contact and fsi-step (docs/cli.md,
// docs/contact.md): materials per region, Dirichlet displacements and tractions on named
// boundaries, contact pairs, and the semismooth Newton settings (`prefix`: "" in solve-contact,
// "contact-" in fsi-step, where --max-iterations is the coupling iteration's).
#pragma once

#include <string>
#include <vector>

#include "app/options.hpp"
#include "mesh/mesh.hpp"
#include "solid/solid_setup.hpp"

namespace fracfsi::solid {

void declare_solid_options(Options& o, const std::string& prefix = "");
// Reads them for `mesh` (read from `source`); UsageError naming the option, InputError naming an
// unknown region. Body force and fluid forces are left to the tool.
SolidSetup solid_setup_from_options(const Options& o, const Mesh& mesh, const std::string& source,
                                    const std::string& prefix = "");

}  // namespace fracfsi::solid
