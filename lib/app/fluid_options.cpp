#include "app/fluid_options.hpp"

#include <algorithm>
#include <cstdlib>

#include <Eigen/Core>

#include "base/error.hpp"
#include "base/parallel.hpp"
#include "fe/quadrature.hpp"
#include "fluid/block_ilu_gmres.hpp"
#include "io/mesh_io.hpp"
#include "la/petsc_solver.hpp"

namespace fracfsi {

std::vector<std::string> name_list(const Options& o, const std::string& option) {
  std::vector<std::string> out;
  for (const auto& v : o.get_all(option))
    for (const auto& n : split(v, ','))
      if (!n.empty()) out.push_back(n);
  return out;
}

void declare_fluid_options(Options& o, const std::string& prefix, bool automatic_coupling) {
  o.option("density", "RHO", "fluid density, kg/m^3", "1000");
  o.option("viscosity", "MU", "dynamic viscosity, Pa s", "1e-3");
  o.option("no-slip", "NAME[,NAME...]", "v = 0 on these boundaries (wins at shared nodes)", "", true);
  o.option("free-slip", "NAME[,NAME...]", "v . n = 0 and no tangential traction", "", true);
  o.option("velocity", "NAME=UX,UY[,UZ]", "constant prescribed velocity, m/s", "", true);
  o.option("parabolic-inflow", "NAME=UMAX", "fully developed profile across NAME with peak UMAX (m/s), inward", "",
           true);
  o.option("pressure", "NAME=P", "traction -p n on NAME (Pa); e.g. --pressure left=1 --pressure right=0", "", true);
  o.option("flux-plane", "NAME=POINT,NORMAL", "report the flow rate through a plane, e.g. mid=0.5,0,1,0", "", true);
  const FluidParameters fp;
  const CouplingParameters cp;
  o.option("coupling", "KIND", std::string("augmented (penalty + Uzawa multiplier), penalty, multiplier (exact), cut (the "
           "fluid on the exact fluid part of cut cells, Nitsche walls, ghost penalty; solve-fluid, fsi-step)") +
           (automatic_coupling ? ", auto (with --solid: cut on one rank with a quadrilateral / hexahedral mesh and no "
                                 "--transfer, --solid-output or volume-coupling option; augmented otherwise)"
                               : ""),
           automatic_coupling ? "auto" : coupling_kind_name(cp.kind));
  o.option("nitsche-penalty", "GAMMA", "--coupling cut: Nitsche penalty gamma_N mu / h on the wall",
           default_text(cp.nitsche_penalty));
  o.option("ghost-penalty", "GU[,GP]", "--coupling cut: ghost-penalty constants of the velocity and pressure "
           "gradient jumps on the faces of cut cells (one value: both)",
           default_text(cp.ghost_penalty_velocity) + "," + default_text(cp.ghost_penalty_pressure));
  o.option("relative-penalty", "EPS", "relative penalty eps of the coupling: kappa_k = (mu int|grad phi_k|^2 + "
           "rho/dt int phi_k) / eps", default_text(cp.relative_penalty));
  o.option("coupling-threshold", "T", "fluid nodes with T_fsi 1 > T are coupled (eq_indicator)",
           default_text(cp.threshold));
  o.option("solid-stabilization", "KIND",
           "fictitious domain, cells inside the solid: fluid (the fluid's tau_M) or reaction (tau_M with the "
           "reaction kappa_k / (rho m_k) of --solid-reaction-penalty: no PSPG mass flux through the solid; with "
           "--coupling multiplier or penalty)", "fluid");
  o.option("solid-reaction-penalty", "EPS", "relative penalty whose reaction enters tau_M under "
           "--solid-stabilization reaction (like --relative-penalty, but only in the stabilisation)",
           default_text(fp.solid_reaction_penalty));
  o.flag("stokes", "drop the convection term (Stokes flow)");
  o.option(prefix + "picard", "N", "Picard iterations before Newton", std::to_string(fp.picard_iterations));
  o.option(prefix + "tolerance", "TOL", "fluid nonlinear solve: residual reduction relative to the first residual",
           default_text(fp.tolerance));
  o.option(prefix + "max-iterations", "N", "fluid nonlinear iterations per solve (per Uzawa round)",
           std::to_string(fp.max_iterations));
  o.option(prefix + "linear-solver", "KIND", std::string("auto (umfpack in 2D and up to 8000 nodes in 3D, ") +
           auto_iterative_kind() + " above), umfpack, gmres-bilu0, bicgstab, gmres" +
           (have_petsc_solver() ? ", petsc (KSP, MPI-distributed; PETSc options after the tool's own), fieldsplit "
                                  "(GMRES + Schur block preconditioner with AMG, MPI-distributed)" : ""),
           fp.linear_solver);
  o.option(prefix + "linear-tolerance", "TOL", "iterative linear solvers: relative residual",
           default_text(fp.linear_tolerance));
  o.option(prefix + "quadrature-order", "N", "polynomial degree integrated exactly", std::to_string(fp.quadrature_order));
  // Old names (docs/cli.md, "Vocabulary").
  o.alias("penalty", "relative-penalty");
  o.alias("indicator-threshold", "coupling-threshold");
  if (!prefix.empty())
    for (const char* knob : {"picard", "linear-solver", "linear-tolerance", "quadrature-order"})
      o.alias(knob, prefix + knob);
}

FluidSetup fluid_setup_from_options(const Options& o, const Mesh& fluid, const std::string& source,
                                    const std::string& prefix) {
  FluidSetup s;
  FluidParameters& prm = s.prm;
  prm.density = o.get_double("density");
  prm.viscosity = o.get_double("viscosity");
  prm.stokes = o.has("stokes");
  const std::string solid_stab = o.get("solid-stabilization");
  if (solid_stab != "fluid" && solid_stab != "reaction")
    throw UsageError("option '--solid-stabilization': expected fluid or reaction, got '" + solid_stab + "'");
  prm.solid_reaction = solid_stab == "reaction";
  prm.solid_reaction_penalty = o.get_double("solid-reaction-penalty");
  prm.picard_iterations = int(o.get_int(prefix + "picard"));
  prm.tolerance = o.get_positive(prefix + "tolerance");
  prm.max_iterations = int(o.get_int(prefix + "max-iterations"));
  prm.linear_solver = o.get(prefix + "linear-solver");
  prm.linear_tolerance = o.get_positive(prefix + "linear-tolerance");
  prm.quadrature_order = int(o.get_int(prefix + "quadrature-order", 0, kMaxQuadratureOrder));
  prm.check();
  if (prm.max_iterations < 1) throw UsageError("option '--" + prefix + "max-iterations': must be >= 1");
  make_fluid_linear_solver(prm.linear_solver, 2, 0, {});  // validates the kind (UsageError)

  FluidBoundaryConditions& bc = s.bc;
  bc.no_slip = name_list(o, "no-slip");
  bc.free_slip = name_list(o, "free-slip");
  for (const auto& v : o.get_all("pressure")) {
    auto [n, p] = name_numbers("pressure", v);
    if (p.size() != 1) throw UsageError("option '--pressure': expected NAME=P, got '" + v + "'");
    bc.pressure[n] = p[0];
  }
  for (const auto& v : o.get_all("parabolic-inflow")) {
    auto [n, p] = name_numbers("parabolic-inflow", v);
    if (p.size() != 1) throw UsageError("option '--parabolic-inflow': expected NAME=UMAX, got '" + v + "'");
    bc.parabolic_inflow[n] = p[0];
  }
  for (const auto& v : o.get_all("velocity")) {
    auto [n, u] = name_numbers("velocity", v);
    if (int(u.size()) != fluid.dim)
      throw UsageError("option '--velocity': expected NAME=" + std::string(fluid.dim == 2 ? "UX,UY" : "UX,UY,UZ") +
                       ", got '" + v + "'");
    bc.velocity[n] = Eigen::Vector3d(u[0], u[1], fluid.dim == 3 ? u[2] : 0.0);
  }
  for (const auto& v : o.get_all("flux-plane")) s.planes.push_back(parse_flux_plane("flux-plane", v, fluid.dim));
  for (const auto* list : {&bc.no_slip, &bc.free_slip})
    for (const auto& n : *list) boundary_facets(fluid, n, source);
  for (const auto& [n, v] : bc.velocity) boundary_facets(fluid, n, source);
  for (const auto& [n, v] : bc.parabolic_inflow) boundary_facets(fluid, n, source);
  for (const auto& [n, v] : bc.pressure) boundary_facets(fluid, n, source);

  const std::string kind = o.get("coupling");  // auto: augmented until choose_coupling
  if (kind != "augmented" && kind != "penalty" && kind != "multiplier" && kind != "cut" && kind != "auto")
    throw UsageError("option '--coupling': expected augmented, penalty, multiplier or cut, got '" + kind + "'");
  s.coupling.kind = kind == "augmented" ? CouplingKind::Augmented
                    : kind == "penalty" ? CouplingKind::Penalty
                    : kind == "cut"     ? CouplingKind::Cut
                                        : CouplingKind::Multiplier;
  s.coupling.nitsche_penalty = o.get_double("nitsche-penalty");
  {
    const std::vector<std::string> g = split(o.get("ghost-penalty"), ',');
    std::vector<double> v;
    for (const auto& t : g) {
      char* end = nullptr;
      const double x = std::strtod(t.c_str(), &end);
      if (t.empty() || *end) throw UsageError("option '--ghost-penalty': expected GU[,GP], got '" + o.get("ghost-penalty") + "'");
      v.push_back(x);
    }
    if (v.empty() || v.size() > 2)
      throw UsageError("option '--ghost-penalty': expected GU[,GP], got '" + o.get("ghost-penalty") + "'");
    s.coupling.ghost_penalty_velocity = v[0];
    s.coupling.ghost_penalty_pressure = v.size() == 2 ? v[1] : v[0];
  }
  s.coupling.relative_penalty = o.get_double("relative-penalty");
  s.coupling.threshold = o.get_double("coupling-threshold");
  s.coupling.check();
  return s;
}

namespace {

// Why the cut coupling cannot take this run (empty: it can).
std::string cut_excluded(const Options& o, const Mesh& fluid, const FluidParameters& prm) {
  if (o.has("transfer")) return "--transfer gives the volume coupling's operator";
  if (o.has("solid-output")) return "--solid-output asks for the nodal force B^T lambda of the volume coupling";
  for (const char* k : {"relative-penalty", "coupling-threshold", "solid-stabilization", "solid-reaction-penalty"})
    if (o.has(k)) return std::string("--") + k + " is an option of the volume coupling";
  if (mpi_size() > 1) return "the run has " + std::to_string(mpi_size()) + " ranks (cut cells run on one)";
  if (prm.linear_solver == "petsc" || prm.linear_solver == "fieldsplit")
    return "--linear-solver " + prm.linear_solver + " is distributed (cut cells run on one rank)";
  static const int kRef[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  for (const CellBlock& b : fluid.cells) {
    if (b.type != CellType::Quadrilateral && b.type != CellType::Hexahedron)
      return "the fluid mesh is not made of quadrilaterals / hexahedra";
    // transfer/cut_cells needs affine cells: x_i = x_0 + J ref_i (its tolerance or looser)
    const int nv = fluid.dim == 3 ? 8 : 4;
    for (Index r = 0; r < b.size(); ++r) {
      auto x = [&](int i) { return Eigen::Vector3d(fluid.points.row(b.conn(r, i)).transpose()); };
      Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
      J.col(0) = x(1) - x(0), J.col(1) = x(3) - x(0);
      if (fluid.dim == 3) J.col(2) = x(4) - x(0);
      double h = 0;
      for (int i = 0; i < nv; ++i) h = std::max(h, (x(i) - x(0)).norm());
      for (int i = 0; i < nv; ++i)
        if ((x(0) + J * Eigen::Vector3d(kRef[i][0], kRef[i][1], kRef[i][2]) - x(i)).norm() > 1e-10 * h)
          return "fluid cell " + std::to_string(r) + " is not a parallelogram / parallelepiped";
    }
  }
  return "";
}

}  // namespace

std::pair<std::string, std::string> choose_coupling(const Options& o, const Mesh& fluid, const FluidParameters& prm,
                                                    CouplingParameters& coupling) {
  if (o.get("coupling") != "auto" || !o.has("solid")) return {};
  const std::string why = cut_excluded(o, fluid, prm);
  coupling.kind = why.empty() ? CouplingKind::Cut : CouplingKind::Augmented;
  if (why.empty())
    return {"coupling", "cut (auto: --solid on one rank, quadrilateral / hexahedral cells, no --transfer; the walls "
                        "on the exact intersections are the most accurate coupling measured, docs/fluid.md \"Which "
                        "coupling\"; --coupling augmented for the paper's volume coupling)"};
  return {"coupling", "augmented, the paper's volume coupling (auto: " + why + ")"};
}

}  // namespace fracfsi
