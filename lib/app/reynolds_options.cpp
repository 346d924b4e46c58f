#include "app/reynolds_options.hpp"

#include "app/fluid_options.hpp"
#include "base/error.hpp"
#include "mesh/lookup.hpp"

namespace fracfsi {

void declare_reynolds_options(Options& o) {
  const ReynoldsParameters d;
  o.option("viscosity", "MU", "dynamic viscosity, Pa s", default_text(d.viscosity));
  o.option("density", "RHO", "fluid density, kg/m^3 (the Reynolds number of the validity decision)",
           default_text(d.density));
  o.option("pressure", "NAME=P", "pressure on the boundary NAME (Pa); e.g. --pressure xmin=1 --pressure xmax=0", "",
           true);
  o.option("no-slip", "NAME[,NAME...]", "no flow through these boundaries (also every boundary not named)", "", true);
  o.option("closed-aperture", "A_MIN", "nodes with aperture <= A_MIN (m) are in contact: their triangles are "
           "impermeable", default_text(d.contact_aperture));
  o.option("contact", "MORTAR:NONMORTAR", "with a solve-contact/fsi-step input: the pair whose non-mortar surface "
           "is a fracture (default: every pair of the file)", "", true);
  o.option("closure", "STATE.h5", "a solve-contact output / fsi-step state whose closure (reference gap - gap, on each\n"
           "      --contact pair's non-mortar surface, in plane order) is taken off the grid apertures");
  o.option("closure-reference", "STATE0.h5", "the state the closure is measured from (the unloaded one); with --closure");
  o.option("scene", "rough3", "the input grids are the rough3 scene's fractures main [upper [lower]] (missing branches\n"
           "      reuse the main one), placed as surf2solid --scene rough3 places them (docs/reynolds.md)");
  o.option("size", "LX,LY,LZ", "rough3: the scene's box in m", "0.096,0.044,0.044");
  o.option("intersection-x", "X", "rough3: x in m where the branches meet the main fracture (default 0.4 LX)");
  o.option("branch-angles", "UP,LOW", "rough3: degrees between the main fracture and the upper / lower branch", "15,15");
  o.option("surface-origin", "X0,Y0", "rough3: surface coordinates of the box corner (0,0) (default: the main grid's corner)");
  o.option("linear-solver", "KIND", "cholmod (sparse Cholesky; the matrix is SPD), umfpack, cg, auto",
           d.linear_solver);
}

ReynoldsSetup reynolds_setup_from_options(const Options& o, const Mesh& surface, const std::string& source,
                                          const std::string& prefix) {
  ReynoldsSetup s;
  s.prm.viscosity = o.get_positive("viscosity");
  s.prm.density = o.get_positive("density");
  s.prm.contact_aperture = o.get_double("closed-aperture");
  if (!(s.prm.contact_aperture >= 0)) throw UsageError("option '--closed-aperture': must be >= 0");
  s.prm.linear_solver = o.get_choice(prefix + "linear-solver", {"cholmod", "umfpack", "cg", "auto"});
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

bool rough3_network_from_options(const Options& o, Rough3NetworkParams& p) {
  if (!o.has("scene")) {
    for (const char* n : {"size", "intersection-x", "branch-angles", "surface-origin"})
      if (o.has(n)) throw UsageError(std::string("option '--") + n + "' needs --scene rough3");
    return false;
  }
  if (o.get("scene") != "rough3") throw UsageError("option '--scene': unknown scene '" + o.get("scene") + "' (rough3)");
  const auto size = o.get_numbers("size", 3);
  for (double v : size)
    if (!(v > 0) || !std::isfinite(v)) throw UsageError("option '--size': lengths must be positive");
  p.lx = size[0], p.ly = size[1], p.lz = size[2];
  p.x_intersection = o.has("intersection-x") ? o.get_positive("intersection-x") : -1;
  const auto ang = o.get_numbers("branch-angles", 2);
  p.angle_upper = ang[0], p.angle_lower = ang[1];
  for (double a : ang)
    if (!(a > 0 && a < 90)) throw UsageError("option '--branch-angles': angles must lie in (0, 90) degrees");
  if (o.has("surface-origin")) {
    const auto v = o.get_numbers("surface-origin", 2);
    p.origin = {v[0], v[1]}, p.origin_given = true;
  }
  return true;
}

}  // namespace fracfsi
