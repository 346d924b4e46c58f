#include "app/reynolds_options.hpp"

#include "app/fluid_options.hpp"
#include "base/error.hpp"
#include "mesh/lookup.hpp"

namespace fracfsi {

void declare_reynolds_options(Options& o) {
  const ReynoldsParameters d;
  o.option("viscosity", "MU", "dynamic viscosity, Pa s", default_text(d.viscosity));
  o.option("pressure", "NAME=P", "pressure on the boundary NAME (Pa); e.g. --pressure xmin=1 --pressure xmax=0", "",
           true);
  o.option("no-slip", "NAME[,NAME...]", "no flow through these boundaries (also every boundary not named)", "", true);
  o.option("closed-aperture", "A_MIN", "nodes with aperture <= A_MIN (m) are in contact: their triangles are "
           "impermeable", default_text(d.contact_aperture));
  o.option("contact", "MORTAR:NONMORTAR", "with a solve-contact/fsi-step input: the pair whose non-mortar surface "
           "is a fracture (default: every pair of the file)", "", true);
  o.option("linear-solver", "KIND", "cholmod (sparse Cholesky; the matrix is SPD), umfpack, cg, auto",
           d.linear_solver);
}

ReynoldsSetup reynolds_setup_from_options(const Options& o, const Mesh& surface, const std::string& source) {
  ReynoldsSetup s;
  s.prm.viscosity = o.get_positive("viscosity");
  s.prm.contact_aperture = o.get_double("closed-aperture");
  if (!(s.prm.contact_aperture >= 0)) throw UsageError("option '--closed-aperture': must be >= 0");
  s.prm.linear_solver = o.get_choice("linear-solver", {"cholmod", "umfpack", "cg", "auto"});
  for (const auto& v : o.get_all("pressure")) {
    auto [n, p] = name_numbers("pressure", v);
    if (p.size() != 1) throw UsageError("option '--pressure': expected NAME=P, got '" + v + "'");
    s.bc.pressure[n] = p[0];
  }
  if (s.bc.pressure.empty()) throw UsageError("option '--pressure': at least one pressure boundary is needed");
  s.bc.no_flow = name_list(o, "no-slip");
  for (const auto& [n, p] : s.bc.pressure) boundary_facets(surface, n, source);
  for (const auto& n : s.bc.no_flow) {
    boundary_facets(surface, n, source);
    if (s.bc.pressure.count(n)) throw UsageError("option '--no-slip': boundary '" + n + "' also has a --pressure");
  }
  return s;
}

}  // namespace fracfsi
