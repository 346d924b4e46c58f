#include "app/reynolds_options.hpp"

#include <cmath>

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
  o.option("scene", "NAME", "rough3: the input grids are the scene's fractures main [upper [lower]] (missing branches\n"
           "      reuse the main one), placed as surf2solid --scene rough3 places them; benchmark2d, benchmark3d: the\n"
           "      scene's channel network of constant aperture, no input (docs/reynolds.md)");
  o.option("size", "LX,LY[,LZ]", "the scene's box in m (default: rough3 0.096,0.044,0.044; benchmark2d 0.01,0.005;\n"
           "      benchmark3d 0.01,0.005,0.005 with y the width)");
  o.option("aperture", "A", "benchmarks: the channels' aperture in m (normal to each channel)", "3e-4");
  o.option("intersection-x", "X", "x in m where the branches meet the main fracture (default: rough3 0.4 LX, benchmarks\n"
           "      0.002)");
  o.option("branch-angles", "UP,LOW", "degrees between the main fracture and the upper / lower branch (default: rough3\n"
           "      15,15; benchmarks 30,40)");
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

std::string reynolds_scene(const Options& o) {
  if (!o.has("scene")) {
    for (const char* n : {"size", "aperture", "intersection-x", "branch-angles", "surface-origin"})
      if (o.has(n)) throw UsageError(std::string("option '--") + n + "' needs --scene");
    return "";
  }
  const std::string s = o.get("scene");
  if (s != "rough3" && s != "benchmark2d" && s != "benchmark3d")
    throw UsageError("option '--scene': unknown scene '" + s + "' (rough3, benchmark2d, benchmark3d)");
  if (s == "rough3" && o.has("aperture")) throw UsageError("option '--aperture': only for the benchmark scenes");
  if (s != "rough3" && o.has("surface-origin")) throw UsageError("option '--surface-origin': only for --scene rough3");
  return s;
}

namespace {

std::vector<double> scene_size(const Options& o, int n, std::vector<double> fallback) {
  const auto size = o.has("size") ? o.get_numbers("size", n) : fallback;
  for (double v : size)
    if (!(v > 0) || !std::isfinite(v)) throw UsageError("option '--size': lengths must be positive");
  return size;
}

std::vector<double> branch_angles(const Options& o, std::vector<double> fallback) {
  const auto ang = o.has("branch-angles") ? o.get_numbers("branch-angles", 2) : fallback;
  for (double a : ang)
    if (!(a > 0 && a < 90)) throw UsageError("option '--branch-angles': angles must lie in (0, 90) degrees");
  return ang;
}

}  // namespace

bool rough3_network_from_options(const Options& o, Rough3NetworkParams& p) {
  if (reynolds_scene(o) != "rough3") return false;
  const auto size = scene_size(o, 3, {0.096, 0.044, 0.044});
  p.lx = size[0], p.ly = size[1], p.lz = size[2];
  p.x_intersection = o.has("intersection-x") ? o.get_positive("intersection-x") : -1;
  const auto ang = branch_angles(o, {15, 15});
  p.angle_upper = ang[0], p.angle_lower = ang[1];
  if (o.has("surface-origin")) {
    const auto v = o.get_numbers("surface-origin", 2);
    p.origin = {v[0], v[1]}, p.origin_given = true;
  }
  return true;
}

bool benchmark_network_from_options(const Options& o, BenchmarkNetworkParams& p) {
  const std::string scene = reynolds_scene(o);
  if (scene != "benchmark2d" && scene != "benchmark3d") return false;
  p.dim = scene == "benchmark2d" ? 2 : 3;
  const auto size = scene_size(o, p.dim, p.dim == 2 ? std::vector<double>{0.01, 0.005}
                                                   : std::vector<double>{0.01, 0.005, 0.005});
  p.length = size[0];
  p.width = p.dim == 3 ? size[1] : 0;
  p.height = size.back();
  p.aperture = o.get_positive("aperture");
  p.x_intersection = o.has("intersection-x") ? o.get_positive("intersection-x") : 0.002;
  const auto ang = branch_angles(o, {30, 40});
  p.angle_upper = ang[0], p.angle_lower = ang[1];
  return true;
}

}  // namespace fracfsi
