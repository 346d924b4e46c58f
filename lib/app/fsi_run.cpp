#include "app/fsi_run.hpp"

#include <cstdio>

#include "app/fluid_options.hpp"
#include "app/model_decisions.hpp"
#include "app/reynolds_options.hpp"
#include "app/side_names.hpp"
#include "app/scene_file.hpp"
#include "app/solid_options.hpp"
#include "base/error.hpp"

namespace fracfsi {

void declare_fsi_step_options(Options& o) {
  o.option("fluid-mesh", "FLUID.h5", "first step only: the fluid mesh (quadrilaterals/hexahedra, may be refined)");
  o.option("scene-file", "SCENE.toml", std::string("scene file (docs/scene-file.md): its materials, conditions, contact pairs, "
              "models and the displacement of the step at --load; options given here override") +
              (scene_files_supported() ? "" : " (not in this build: no libtoml11-dev)"));
  o.option("tolerance", "TOL", "coupling: relative step length to stop at", "1e-9");
  o.option("max-iterations", "N", "coupling iterations before the step fails (exit 1)", "20");
  o.option("load", "VALUE", "load parameter of this step, recorded for closure curves (e.g. the closure in m)", "0");
  o.option("relaxation", "aitken|none|OMEGA", "relaxation of the solid displacement between coupling iterations: "
              "Aitken's dynamic factor in (0, 1], none (the paper's plain block Gauss-Seidel), or a fixed factor", "none");
  o.option("time-step", "DT", "one BDF2 step of DT s (solid velocity (u - u_n)/DT); default: quasi-static, steady");
  o.flag("rigid", "no solid solve: the solid keeps its displacement (a rigid immersed body); = --model-solid rigid");
  o.flag("dry", "no fluid solve (contact only, no fluid force)");
  o.flag("fluid-follows-solid", "map the fluid box, axis by axis, onto the deformed solid's bounding box (scenes\n"
            "      whose solid fills the box: no fluid layer opens between a loaded face and the box)");
  o.flag("no-solver-reuse", "rebuild the contact and fluid solvers in every coupling iteration (default: keep the\n"
            "      stiffness, contact rows, factorisations, fluid pattern and linear solver across them; same results)");
  o.flag("check", "with --scene-file: validate the scene file only (exit 0 or 2, no other work)");
  o.flag("accept-unconverged", "restart from STATE_IN even if it is a step that did not converge (an .unconverged.h5\n"
            "      file or /state converged = 0); refused otherwise");
  o.alias("scene", "scene-file");  // surf2solid's --scene names a scene, this one reads a file
  solid::declare_solid_options(o, "contact-");
  declare_solid_model_options(o);
  declare_fluid_options(o, "fluid-");
  declare_flow_model_options(o, /*with_reynolds=*/true);
  o.option("closed-aperture", "A_MIN", "--flow reynolds: nodes with aperture <= A_MIN (m) are contact: their "
           "triangles are impermeable", "0");
}

StaggeredParameters staggered_parameters_from_options(const Options& o) {
  StaggeredParameters prm;
  prm.tolerance = o.get_double("tolerance");
  prm.max_iterations = int(o.get_int("max-iterations"));
  prm.load = o.get_double("load");
  prm.fluid = !o.has("dry");
  prm.fluid_follows_solid = o.has("fluid-follows-solid");
  prm.solver_reuse = !o.has("no-solver-reuse");
  if (o.has("time-step")) prm.time_step = o.get_double("time-step");
  const std::string relax = o.get("relaxation");
  if (relax == "aitken") prm.relaxation = Relaxation::Aitken;
  else if (relax == "none") prm.relaxation = Relaxation::None;
  else {
    prm.relaxation = Relaxation::Fixed;
    prm.omega = to_double("relaxation", relax);
    if (!(prm.omega > 0 && prm.omega <= 1)) throw UsageError("option '--relaxation': a fixed factor must lie in (0, 1]");
  }
  if (!(prm.tolerance > 0)) throw UsageError("option '--tolerance': must be positive");
  if (prm.max_iterations < 1) throw UsageError("option '--max-iterations': must be >= 1");
  if (o.has("time-step") && !(prm.time_step > 0)) throw UsageError("option '--time-step': must be positive");
  return prm;
}

std::unique_ptr<ReynoldsCoupling> reynolds_coupling_from_options(const Options& o, const Mesh& solid,
                                                                  const solid::SolidSetup& s, bool rigid,
                                                                  const std::string& source) {
  if (o.has("fluid-mesh"))
    throw UsageError("option '--fluid-mesh': --flow reynolds has no fluid mesh (its fluid lives on the fracture surfaces)");
  if (o.has("time-step")) throw UsageError("option '--time-step': --flow reynolds is steady (quasi-static steps only)");
  if (o.has("dry")) throw UsageError("option '--dry' contradicts '--flow reynolds'");
  if (rigid) throw UsageError("--flow reynolds needs an elastic solid (the fracture's aperture is the contact solution)");
  if (s.pairs.empty())
    throw UsageError("--flow reynolds needs the fractures: give --contact MORTAR:NONMORTAR pairs");
  auto r = std::make_unique<ReynoldsCoupling>(solid, s.pairs, source);
  add_axis_sides(r->surface().mesh, o);
  const ReynoldsSetup rs = reynolds_setup_from_options(o, r->surface().mesh, source + ": the fracture surface", "fluid-");
  r->conditions.prm = rs.prm;
  r->conditions.bc = rs.bc;
  return r;
}

std::string unconverged_path(const std::string& out) {
  const auto dot = out.find_last_of('.'), slash = out.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return out + ".unconverged.h5";
  return out.substr(0, dot) + ".unconverged" + out.substr(dot);
}

std::string coupling_failure(const std::vector<CouplingIterate>& h, int max_iterations, const std::string& kept_in) {
  const CouplingIterate& last = h.back();
  const bool growing = h.size() >= 3 && h[h.size() - 1].step_solid > h[h.size() - 3].step_solid;
  char buf[160];
  std::snprintf(buf, sizeof buf, " (last relative steps: solid %.3g, fluid %.3g, relaxation %.3g)", last.step_solid,
                last.step_fluid, last.omega);
  return std::string(growing ? "the coupling diverges: the solid's steps grow" : "the coupling did not converge") +
         " in " + std::to_string(max_iterations) + " iterations" + buf +
         (growing ? "; the solid is too soft for the fluid force of this step (load it in smaller "
                    "steps, e.g. of pressure, or check its stiffness)"
                  : "") +
         "; last iterate kept in " + kept_in;
}

std::string fsi_step_summary(const StaggeredSolver& step, bool with_fluid) {
  std::string s = "step " + std::to_string(step.state().step) + ": " + std::to_string(step.history().size()) +
                  " coupling iterations";
  char buf[160];
  for (const auto& [name, q] : step.fluid_summary().flow_rates)
    if (name == "right" || name == "outlet") {
      std::snprintf(buf, sizeof buf, ", Q[%s] = %.4g", name.c_str(), q);
      s += buf;
    }
  for (const PlaneStats& p : step.plane_stats()) {
    std::snprintf(buf, sizeof buf, ", %s: aperture %.4g m, contact %.3g", p.name.c_str(), p.mean_aperture,
                  p.contact_fraction);
    s += buf;
  }
  if (const ReynoldsCoupling* r = step.reynolds()) {
    const HydraulicAperture h = r->hydraulic();
    if (h.defined) {
      std::snprintf(buf, sizeof buf, ", Reynolds Q %.4g m^3/s %s->%s, a_h %.4g m", h.flow, h.inlet.c_str(),
                    h.outlet.c_str(), h.aperture);
      s += buf;
    }
    std::snprintf(buf, sizeof buf, ", Reynolds contact %.3g", r->solution().contact_fraction);
    s += buf;
  }
  if (!with_fluid) return s;
  const int dim = step.state().solid.dim;
  const Eigen::RowVectorXd F = step.state().fluid_force.colwise().sum();
  if (dim == 2) std::snprintf(buf, sizeof buf, ", fluid force (%.4g, %.4g) N", F[0], F[1]);
  else std::snprintf(buf, sizeof buf, ", fluid force (%.4g, %.4g, %.4g) N", F[0], F[1], F[2]);
  return s + buf;
}

}  // namespace fracfsi
