#include "fluid/fluid_solver.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "base/error.hpp"
#include "base/format.hpp"
#include "base/parallel.hpp"
#include "fe/assembly.hpp"
#include "fe/dirichlet.hpp"
#include "fe/geometry.hpp"
#include "fluid/block_ilu_gmres.hpp"
#include "fluid/boundary_data.hpp"
#include "fluid/condense_columns.hpp"
#include "fluid/cut_boundary.hpp"
#include "fluid/cut_quadrature.hpp"
#include "fluid/ghost_penalty.hpp"
#include "fluid/nitsche.hpp"
#include "fluid/ns_element.hpp"
#include "fluid/schur_preconditioner.hpp"
#include "la/solver_checks.hpp"
#include "mesh/lookup.hpp"

namespace fracfsi {

namespace {

std::string fmt(double v) { return format_number(v); }

double inf_norm(const Vector& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

}  // namespace

void FluidParameters::check() const {
  if (!(density > 0) || !std::isfinite(density)) throw InputError("--density must be a positive number");
  if (!(viscosity > 0) || !std::isfinite(viscosity))
    throw InputError("--viscosity must be a positive number (dynamic viscosity, Pa s)");
  if (scheme == TimeScheme::BDF2 && !(time_step > 0 && std::isfinite(time_step)))
    throw InputError("--time-step must be a positive number");
  if (!(solid_reaction_penalty > 0) || !std::isfinite(solid_reaction_penalty))
    throw InputError("--solid-reaction-penalty must be a positive number");
}

FluidSolver::FluidSolver(const Mesh& mesh, FluidParameters prm, FluidBoundaryConditions bc,
                         CouplingParameters coupling)
    : mesh_(mesh), prm_(std::move(prm)), bc_(std::move(bc)), coupling_prm_(coupling), dim_(mesh.dim) {}

void FluidSolver::set_coupling(FsiCouplingInput in) { coupling_input_ = std::move(in); }

void FluidSolver::set_cut(CutInput in) { cut_ = std::move(in); }

void FluidSolver::reuse_structures(FluidSolver& previous, bool same_geometry) {
  if (setup_done_ || !previous.setup_done_) throw std::logic_error("FluidSolver::reuse_structures: before setup(), of a set-up solver");
  if (previous.mesh_.num_points() != mesh_.num_points() || previous.mesh_.num_cells() != mesh_.num_cells() ||
      previous.prm_.linear_solver != prm_.linear_solver)
    return;
  if (!cut_ && !previous.cut_ && previous.pattern_.rows() > 0) pattern_.swap(previous.pattern_), reused_pattern_ = true;
  if (previous.distributed_) partition_ = std::move(previous.partition_), have_partition_ = true;
  // fieldsplit keeps its Schur mass (the geometry's and the cut's); so does an auto solver that switched to it
  const bool fieldsplit = previous.linear_chosen_.rfind("fieldsplit", 0) == 0 ||
                          (previous.linear_solver_ && previous.linear_solver_->info().method.find("(auto: ") != std::string::npos);
  if (previous.linear_solver_ && (!fieldsplit || (same_geometry && !cut_ && !previous.cut_))) {
    linear_solver_ = std::move(previous.linear_solver_);
    linear_chosen_ = previous.linear_chosen_;
    schur_mass_ = previous.schur_mass_;
    reused_solver_ = true;
    linear_solver_->free_preconditioner();  // the last factors are not alive next to the new set-up and assembly
  }
}

// ---------------------------------------------------------------------------------------------
// 1. Setup: dofs, pattern, boundary data, coupling, constraints.
void FluidSolver::setup() {
  if (dim_ != 2 && dim_ != 3) throw InputError("fluid mesh must be 2D or 3D");
  prm_.check();
  const int c = components();
  ndofs_ = mesh_.num_points() * c;  // cut: setup_cut numbers the nodes with unknowns only
  node_index_.resize(size_t(mesh_.num_points()));
  for (Index p = 0; p < mesh_.num_points(); ++p) node_index_[size_t(p)] = p;
  AssemblyOptions ao;
  ao.components = c;
  // cut: one rank, the serial assembly over the active unknowns (fieldsplit then runs serially)
  distributed_ = prm_.linear_solver == "petsc" || (prm_.linear_solver == "fieldsplit" && (!cut_ || mpi_size() > 1));
  if (distributed_) {
    if (!have_partition_) partition_ = partition_mesh(mesh_, mpi_size());  // (topology only: reuse_structures)
    local_sets_ = part_cell_sets(mesh_, partition_.cell_part, mpi_rank());
    if (partition_.parts > 1) decide("partition", partition_.describe() + "; each rank assembles its cells");
  } else {
    local_sets_ = cell_sets(mesh_);
    if (!cut_ && !reused_pattern_) {
      SparseMatrix p = sparsity_pattern(mesh_, ao);
      pattern_.swap(p);  // (Eigen 3.4 has no move assignment: = would hold two copies)
    }
  }
  if (cut_) setup_cut();
  else if (coupling_input_ && coupling_prm_.kind == CouplingKind::Cut)
    throw InputError("--coupling cut needs the cut cells of the solid (set_cut, not set_coupling)");
  orientation_ = facet_orientation(mesh_);

  // Neumann data: traction -p n (eq_bc_f_nm) on the pressure boundaries.
  neumann_ = Vector::Zero(ndofs_);
  for (const auto& [name, p] : bc_.pressure)
    if (!cut_) add_pressure_traction(mesh_, name, p, orientation_, c, neumann_);
    else  // cut: on the fluid part of each facet (cut_boundary.hpp)
      for (const FacetPart& f : cut_boundary_facets(mesh_, cut_->cells, name))
        for (size_t a = 0; a < f.nodes.size(); ++a)
          for (int i = 0; i < dim_; ++i)
            if (const Index k = dof(f.nodes[a], i); k >= 0) neumann_[k] -= p * f.normal[i] * f.weight[a];
  for (const auto& [name, umax] : bc_.parabolic_inflow) profiles_[name] = developed_profile(mesh_, name);
  slip_normals_.clear();
  for (const std::string& name : bc_.free_slip) slip_normals_.push_back(nodal_normals(mesh_, {name}, orientation_));

  // Hanging-node dofs (all components, velocity and pressure are both Q1).
  hanging_dofs_.clear();
  for (const NodeConstraint& nc : mesh_.constraints)
    for (int i = 0; i < c; ++i)
      if (dof(nc.node, i) >= 0) hanging_dofs_.push_back(dof(nc.node, i));
  std::sort(hanging_dofs_.begin(), hanging_dofs_.end());

  // Pressure level: fixed at one node when no boundary is left to a traction (all Dirichlet/slip).
  std::set<Index> covered;
  auto cover = [&](const std::string& name) {
    const std::vector<Index>& facets = boundary_facets(mesh_, name);
    covered.insert(facets.begin(), facets.end());
  };
  for (const auto& n : bc_.no_slip) cover(n);
  for (const auto& n : bc_.free_slip) cover(n);
  for (const auto& [n, v] : bc_.velocity) cover(n);
  for (const auto& [n, v] : bc_.parabolic_inflow) cover(n);
  for (const auto& [n, v] : bc_.velocity_function) cover(n);
  for (const auto& [n, v] : bc_.pressure) cover(n);
  pressure_pin_ = -1;
  bool pin = bc_.pressure.empty() && Index(covered.size()) == mesh_.num_facets();
  if (cut_ && !pin) {  // cut: a traction boundary (pressure, do-nothing) must touch the active fluid
    std::set<Index> traction;
    for (const auto& [n, p] : bc_.pressure) {
      const std::vector<Index>& f = boundary_facets(mesh_, n);
      traction.insert(f.begin(), f.end());
    }
    for (Index f = 0; f < mesh_.num_facets(); ++f)
      if (!covered.count(f)) traction.insert(f);
    pin = true;
    for (Index f : traction) {
      const auto [blk, row] = mesh_.locate_facet(f);
      const Connectivity& conn = mesh_.facets[size_t(blk)].conn;
      for (Index a = 0; a < conn.cols(); ++a) {
        const Index k = conn(row, a);
        if (cut_dofs_.active[size_t(k)] && !cut_dofs_.isolated[size_t(k)]) pin = false;
      }
    }
  }
  if (pin) {
    std::vector<char> hanging(size_t(mesh_.num_points()), 0);
    for (const NodeConstraint& nc : mesh_.constraints) hanging[size_t(nc.node)] = 1;
    for (Index p = 0; p < mesh_.num_points() && pressure_pin_ < 0; ++p)
      if (!hanging[size_t(p)] && (!cut_ || (cut_dofs_.active[size_t(p)] && !cut_dofs_.isolated[size_t(p)])))
        pressure_pin_ = p;
    decide("pressure level", "every boundary that touches the fluid carries a velocity condition: p = 0 at node " +
                                 std::to_string(pressure_pin_));
  }

  // Fictitious-domain coupling (eq_coupling_weak, eq_indicator).
  coupling_.reset();
  if (coupling_input_ && !cut_) {
    AssemblyOptions so;
    const SparseMatrix K = stiffness_matrix(mesh_, so);
    const SparseMatrix M = mass_matrix(mesh_, so);
    viscous_diag_ = K.diagonal();
    mass_diag_ = M * Eigen::VectorXd::Ones(M.cols());
    coupling_ = std::make_unique<FsiCoupling>();
    coupling_->in = *coupling_input_;
    coupling_->prm = coupling_prm_;
    const double dt = prm_.scheme == TimeScheme::BDF2 ? prm_.time_step : 0.0;
    coupling_->setup(mesh_, prm_.density, prm_.viscosity, dt, viscous_diag_, mass_diag_);
    decide("fsi coupling", std::string(coupling_kind_name(coupling_prm_.kind)) + " on " +
                               std::to_string(coupling_->nodes.size()) + " of " + std::to_string(mesh_.num_points()) +
                               " fluid nodes with T_fsi 1 > " + fmt(coupling_prm_.threshold) + " (eq_indicator)");
    if (coupling_prm_.kind != CouplingKind::Multiplier)
      decide("fsi penalty", "eps = " + fmt(coupling_prm_.relative_penalty) +
                                " relative to each node's viscous + inertial diagonal, mu int|grad phi_k|^2 + rho/dt int "
                                "phi_k (docs/fluid.md)");
    if (prm_.solid_reaction)
      decide("fsi stabilisation", "tau_M of cells whose nodes are all coupled includes the reaction kappa_k / (rho m_k) "
                                  "of a relative penalty " + fmt(prm_.solid_reaction_penalty) + " (Brinkman-consistent), so that PSPG carries no Darcy flux "
                                  "(tau_M / rho) grad p through the solid (--solid-stabilization reaction)");
    if (coupling_->nodes.empty())
      decide("fsi overlap", "no fluid node passes the indicator: the solid does not constrain the flow");
  }
  decide("discretisation", std::string(is_simplex(mesh_.cell_block().type) ? "P1-P1" : "Q1-Q1") +
                               " with SUPG/PSPG + grad-div, tau of Shakib, Hughes & Johan (1991) in metric form");
  decide("viscous term", "Laplacian form mu grad v : grad w; unlisted boundaries are do-nothing outflows "
                         "(Heywood, Rannacher & Turek 1996)");
  if (!bc_.no_slip.empty() && (!bc_.velocity.empty() || !bc_.parabolic_inflow.empty()))
    decide("shared nodes", "no-slip wins where it meets a prescribed velocity (watertight corners)");

  x_ = Vector::Zero(ndofs_);
  x_old_ = x_old2_ = x_;
  time_ = 0;
  step_ = 0;
  build_constraints(0.0);
  constraints_.distribute(x_);
  if (distributed_)  // the constraints' fill is fixed by setup (only their values change later)
    masters_ = constraints_.node_masters(mesh_.num_points(), c);
  std::string chosen;  // the kind --linear-solver auto resolves to (and a check of the kind)
  const bool coupled_or_simplex = (coupling_ && !coupling_->nodes.empty()) || is_simplex(mesh_.cell_block().type);
  make_fluid_linear_solver(prm_.linear_solver, dim_, long(ndofs_ / c), {}, &chosen, coupled_or_simplex, bool(cut_));
  if (reused_solver_ && chosen != linear_chosen_)  // another kind now (or the last solve fell back to umfpack)
    linear_solver_.reset(), linear_chosen_.clear(), reused_solver_ = false;
  decide("linear solver", chosen + (prm_.linear_solver == "auto" ? " (auto: " + std::to_string(ndofs_ / c) +
                                                                       " nodes, " + std::to_string(dim_) + "D)"
                                                                 : ""));
  setup_done_ = true;
}

void FluidSolver::build_constraints(double t) {
  const int c = components(), d = dim_;
  constraints_ = DofConstraints();
  if (!cut_) constraints_.add_mesh_constraints(mesh_, c);
  else  // hanging nodes with unknowns; masters without unknowns (value 0) drop out (cut_dofs.hpp)
    for (const NodeConstraint& nc : mesh_.constraints)
      for (int i = 0; i < c && dof(nc.node, i) >= 0; ++i) {
        std::vector<std::pair<Index, double>> e;
        for (size_t k = 0; k < nc.masters.size(); ++k)
          if (dof(nc.masters[k], i) >= 0) e.emplace_back(dof(nc.masters[k], i), nc.weights[k]);
        constraints_.add_line(dof(nc.node, i), std::move(e), 0.0, true);
      }
  auto hanging = [&](Index dof) { return std::binary_search(hanging_dofs_.begin(), hanging_dofs_.end(), dof); };
  auto set_velocity = [&](Index node, const Eigen::Vector3d& v, bool overwrite) {
    for (int i = 0; i < d; ++i) {
      const Index k = dof(node, i);
      if (k >= 0 && !hanging(k)) constraints_.add_line(k, {}, v[i], overwrite);
    }
  };
  for (const auto& [name, g] : bc_.velocity_function)
    for (Index p : boundary_nodes(mesh_, name)) {
      Eigen::Vector3d x = mesh_.points.row(p).transpose();
      if (d == 2) x.z() = 0;
      set_velocity(p, g(x, t), true);
    }
  for (const auto& [name, v] : bc_.velocity)
    for (Index p : boundary_nodes(mesh_, name)) set_velocity(p, v, true);
  for (const auto& [name, umax] : bc_.parabolic_inflow) {
    const Eigen::Vector3d dir = -boundary_normal(mesh_, name, orientation_);
    for (const auto& [p, phi] : profiles_.at(name)) set_velocity(p, umax * phi * dir, true);
  }
  for (Index p : boundary_nodes(mesh_, bc_.no_slip)) set_velocity(p, Eigen::Vector3d::Zero(), true);
  // Free slip v . n = 0: an axis-aligned normal fixes that component, otherwise the largest
  // component is expressed by the others (a constraint line with masters on the same node).
  for (const auto& normals : slip_normals_)
    for (const auto& [p, n] : normals) {
      int k = 0;
      for (int i = 1; i < d; ++i)
        if (std::abs(n[i]) > std::abs(n[k])) k = i;
      const Index pk = dof(p, k);
      if (pk < 0 || hanging(pk) || constraints_.is_constrained(pk)) continue;
      std::vector<std::pair<Index, double>> e;
      for (int i = 0; i < d; ++i)
        if (i != k && std::abs(n[i]) > 1e-12 * std::abs(n[k])) e.emplace_back(dof(p, i), -n[i] / n[k]);
      constraints_.add_line(pk, std::move(e), 0.0);
    }
  // Multiplier coupling: v_k = g_k on the indicated nodes (row C with Dhat diagonal).
  if (coupling_ && coupling_prm_.kind == CouplingKind::Multiplier)
    for (size_t r = 0; r < coupling_->nodes.size(); ++r) {
      const Index k = coupling_->nodes[r];
      for (int i = 0; i < d; ++i)
        if (!hanging(k * c + i)) constraints_.add_line(k * c + i, {}, coupling_->target(Index(r), i), false);
    }
  if (pressure_pin_ >= 0) constraints_.add_line(dof(pressure_pin_, d), {}, 0.0, true);
  constraints_.close();
}

// ---------------------------------------------------------------------------------------------
// 2. Assembly of the residual and Jacobian (ns_element.hpp) plus the coupling terms of row F.
void FluidSolver::assemble(const Vector& x, bool matrix, bool picard, bool with_coupling, SparseMatrix* J,
                           Vector& R) const {
  const int c = components(), d = dim_;
  R.setZero(ndofs_);
  // distributed_: the pattern anew (FluidSolver keeps no matrix: the solver's copy is the only one
  // between assemblies, factorize_partial_and_free); otherwise a copy of the kept pattern.
  if (matrix && distributed_) {
    SparseMatrix p = sparsity_pattern(mesh_.num_points(), c, local_sets_, &masters_);
    J->swap(p);  // (Eigen 3.4 has no move assignment: *J = ... would copy)
  } else if (matrix && cut_) {  // cut: built anew, not kept next to the Jacobian (docs/fluid.md "Cut cells")
    SparseMatrix p = cut_pattern();
    J->swap(p);
  } else if (matrix) {
    *J = pattern_;
  }
  NsElementSettings s;
  s.rho = prm_.density;
  s.mu = prm_.viscosity;
  s.stokes = prm_.stokes;
  s.picard = picard;
  s.dt = dt_;
  s.a0 = a0_, s.a1 = a1_, s.a2 = a2_;
  s.force = &prm_.body_force;
  s.time = t_eval_;
  NsElementState st;
  Eigen::VectorXd Fe;
  Eigen::MatrixXd Ke;
  std::vector<Index> dofs;
  const Eigen::MatrixXd G = prm_.viscous_reconstruction ? projected_gradient(x) : Eigen::MatrixXd();
  for (const ElementSet& set : local_sets_) {
    ElementValues full(mesh_, *set.block, prm_.quadrature_order);
    const int nn = full.num_nodes();
    const Index offset = block_offset(mesh_, set.block);
    st.v.resize(nn, d), st.v_old.resize(nn, d), st.v_old2.resize(nn, d), st.p.resize(nn);
    for (Index r : set.rows) {
      // Cut cells (docs/fluid.md "Cut cells"): Solid cells carry nothing, Cut cells their fluid part.
      std::optional<ElementValues> part;
      if (cut_) {
        const Index cell = offset + r;
        const CutState cs = cut_->cells.state[size_t(cell)];
        if (cs == CutState::Solid) continue;
        if (cs == CutState::Cut)
          part.emplace(mesh_, *set.block,
                       cut_rule(mesh_, *set.block, r, cut_->cells.volume, cut_->cells.volume_offset[size_t(cell)],
                                cut_->cells.volume_offset[size_t(cell) + 1]));
      }
      ElementValues& ev = part ? *part : full;
      ev.reinit(r);
      for (int a = 0; a < nn; ++a) {
        const Index k = ev.node(a);
        for (int i = 0; i < d; ++i) {
          st.v(a, i) = value(x, k, i);
          if (dt_ > 0) st.v_old(a, i) = value(x_old_, k, i), st.v_old2(a, i) = value(x_old2_, k, i);
        }
        st.p[a] = value(x, k, d);
      }
      if (G.size()) {
        st.grad_proj.resize(nn, d * d);
        for (int a = 0; a < nn; ++a) st.grad_proj.row(a) = G.row(ev.node(a));
      }
      s.reaction = 0;
      if (prm_.solid_reaction && coupling_ && !coupling_->nodes.empty()) {
        // --solid-stabilization reaction: on a cell whose nodes are all tied to the solid, the reaction
        // kappa_k / (rho m_k) of the relative penalty --solid-reaction-penalty enters tau_M (Brinkman-consistent),
        // so that PSPG's (tau_M / rho) grad q . grad p moves no mass through the solid (with the
        // fluid's tau_M it carries a Darcy-like flux through coarse solid cells, from the inlet side
        // to the outlet side, that doubled the 2D benchmark's outlet flow rate).
        double sigma = 0;
        for (int a = 0; a < nn && sigma >= 0; ++a) {
          const Index k = ev.node(a);
          if (coupling_->index_of[size_t(k)] < 0 || !(mass_diag_[k] > 0)) sigma = -1;
          else sigma += (prm_.viscosity * viscous_diag_[k] + (dt_ > 0 ? prm_.density / dt_ : 0.0) * mass_diag_[k]) /
                        (prm_.solid_reaction_penalty * prm_.density * mass_diag_[k]) / nn;
        }
        if (sigma > 0) s.reaction = sigma;
      }
      ns_element(ev, s, st, Fe, matrix ? &Ke : nullptr);
      cell_dofs(*set.block, r, dofs);
      add_vector(R, dofs, Fe);
      if (matrix && distributed_) constraints_.add_condensed_element_matrix(*J, dofs, Ke);
      else if (matrix) add_matrix(*J, dofs, Ke);
    }
  }
  if (cut_) assemble_cut_terms(x, matrix, picard, J, R);
  if (distributed_) mpi_sum(R.data(), size_t(R.size()));
  R -= neumann_;
  // Penalty P_f = eps^-1 I M_f (lumped) and the Uzawa multiplier (eq_coupling_weak).
  if (with_coupling && coupling_ && coupling_prm_.kind != CouplingKind::Multiplier)
    for (size_t r = 0; r < coupling_->nodes.size(); ++r) {
      const Index k = coupling_->nodes[r];
      const double kappa = coupling_->kappa[Index(r)];
      for (int i = 0; i < d; ++i) {
        const Index dof = k * c + i;
        R[dof] += kappa * (x[dof] - coupling_->target(Index(r), i)) + coupling_->uzawa(Index(r), i);
        if (matrix && distributed_ && partition_.node_part[size_t(k)] == mpi_rank())
          constraints_.add_condensed_element_matrix(*J, {dof}, Eigen::MatrixXd::Constant(1, 1, kappa));
        else if (matrix && !distributed_)
          J->coeffRef(int(dof), int(dof)) += kappa;
      }
    }
}

Eigen::MatrixXd FluidSolver::projected_gradient(const Vector& x) const {
  // G_a = (int N_a grad v) / (int N_a): lumped L2 projection of grad v (Jansen et al. 1999).
  const int d = dim_;
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(mesh_.num_points(), d * d);
  Eigen::VectorXd m = Eigen::VectorXd::Zero(mesh_.num_points());
  for_each_element(mesh_, cell_sets(mesh_), 2, [&](const ElementValues& ev) {
    const int nn = ev.num_nodes();
    for (int q = 0; q < ev.num_points(); ++q) {
      Eigen::MatrixXd gv = Eigen::MatrixXd::Zero(d, d);
      for (int a = 0; a < nn; ++a)
        for (int i = 0; i < d; ++i) gv.row(i) += value(x, ev.node(a), i) * ev.grad(q).row(a);
      for (int a = 0; a < nn; ++a) {
        const double w = ev.N(q, a) * ev.JxW(q);
        m[ev.node(a)] += w;
        for (int i = 0; i < d; ++i)
          for (int j = 0; j < d; ++j) G(ev.node(a), i * d + j) += w * gv(i, j);
      }
    }
  });
  for (Index k = 0; k < G.rows(); ++k)
    if (m[k] > 0) G.row(k) /= m[k];
  return G;
}

SparseMatrix FluidSolver::condensed_jacobian() const {
  SparseMatrix J;
  Vector R;
  assemble(x_, true, false, true, &J, R);
  Vector b = -R;
  constraints_.condense(J, b, true);
  return J;
}

Vector FluidSolver::fluid_residual() const {
  Vector R;
  assemble(x_, false, false, false, nullptr, R);
  return R;
}

// ---------------------------------------------------------------------------------------------
// 3. Nonlinear solve: Newton with backtracking line search on |P^T R| (Picard start, Picard
//    fallback when a Newton direction does not descend), Uzawa rounds for the augmented coupling.
void FluidSolver::newton_loop(NonlinearReport& rep) {
  const Index nn = ndofs_ / components();
  SolverOptions so;
  so.tolerance = prm_.linear_tolerance;
  if (distributed_ && partition_.parts > 1) so.node_rank = partition_.node_part;
  *schur_mass_ = [this] {  // cut: M_p over the fluid domain (fluid/schur_preconditioner.hpp)
    return unknowns_block(schur_pressure_mass(mesh_, prm_.density, prm_.viscosity, dt_, cut_ ? &cut_->cells : nullptr));
  };
  so.schur_mass = [slot = schur_mass_] { return (*slot)(); };
  // auto: an iterative kind gives up after 1000 iterations (healthy systems take 17-80, docs/benchmarks.md)
  // and the direct solver takes over (the fallback below).
  if (prm_.linear_solver == "auto") so.max_iterations = 1000;
  // One linear solver for the whole run: UMFPACK keeps its symbolic analysis across the Newton
  // iterations, Uzawa rounds and time steps while the pattern does not change.
  if (!linear_solver_) {
    const bool coupled_or_simplex = (coupling_ && !coupling_->nodes.empty()) || is_simplex(mesh_.cell_block().type);
    linear_solver_ = make_fluid_linear_solver(prm_.linear_solver, dim_, long(nn), so, &linear_chosen_, coupled_or_simplex,
                                              bool(cut_));
  }
  LinearSolver* solver = linear_solver_.get();
  const std::string& chosen = linear_chosen_;
  Vector R, Rt, xt;
  SparseMatrix J;
  la_detail::Stopwatch sw;
  assemble(x_, false, false, true, nullptr, R);
  rep.seconds_assembly += sw.seconds();
  double norm = constraints_.condense_vector(R).norm();
  const double norm0 = norm;
  rep.residuals.push_back(norm);
  if (!std::isfinite(norm))
    throw SolverError("the initial residual is NaN/Inf: non-finite input data (initial state, boundary values, "
                      "body force or solid velocity)");
  const double atol = prm_.absolute_tolerance;
  if (norm == 0 || norm <= atol) {
    rep.converged = true;
    return;
  }
  for (int it = 0; it < prm_.max_iterations; ++it) {
    const bool picard = prm_.stokes ? false : rep.iterations < prm_.picard_iterations;
    auto direction = [&](bool use_picard) {
      la_detail::Stopwatch sa;
      solver->free_preconditioner();  // not alive next to the new J (kinds that keep their set-up: nothing)
      assemble(x_, true, use_picard, true, &J, R);
      rep.seconds_assembly += sa.seconds();
      Vector b = -R;
      if (distributed_) b = constraints_.condense_vector(b);  // J is condensed element by element
      else condense_columns(constraints_, J, b);  // = constraints_.condense(J, b, true), without its temporaries
      la_detail::Stopwatch sl;
      Vector dx;
      try {
        try {
          // J freed once the solver holds its copy (but kept for auto's fallback below)
          if (distributed_ || prm_.linear_solver != "auto") solver->factorize_partial_and_free(J);
          else solver->factorize(J);
          dx = solver->solve(b);
        } catch (const SolverError& e) {
          // --linear-solver auto: an iterative kind that fails falls back to the direct solver, which
          // checks its memory estimate before factorising (la/umfpack_solver.cpp) and says so if it
          // does not fit. Measured: rough3's closed step on the cut cells (16 832 nodes with unknowns,
          // slivers of 1e-11) left fieldsplit at 1e-5 after 10 000 iterations.
          if (prm_.linear_solver != "auto" || distributed_ || linear_chosen_ == "umfpack" ||
              std::string(e.what()).find("singular") != std::string::npos)
            throw;
          decide("linear solver fallback", linear_chosen_ + " failed (" + e.what() + "): umfpack from nonlinear "
                                           "iteration " + std::to_string(rep.iterations + 1) + " on");
          linear_solver_ = make_fluid_linear_solver("umfpack", dim_, long(nn), so, &linear_chosen_, true);
          solver = linear_solver_.get();
          solver->factorize(J);
          dx = solver->solve(b);
        }
      } catch (const SolverError& e) {
        throw SolverError(std::string("linear solve failed at nonlinear iteration ") + std::to_string(rep.iterations + 1) +
                          ": " + e.what() +
                          (std::string(e.what()).find("singular") == std::string::npos
                               ? ""
                               : "; a singular Jacobian means an undetermined velocity or pressure (check the boundary "
                                 "conditions)"));
      }
      rep.seconds_linear += sl.seconds();
      const SolveInfo info = solver->info();
      rep.linear_residuals.push_back(info.residual);
      rep.linear_iterations.push_back(info.iterations);
      rep.linear_method = info.method.empty() ? chosen : info.method;
      constraints_.distribute(dx, true);
      return dx;
    };
    Vector dx = direction(picard);
    if (picard) ++rep.picard_iterations;
    ++rep.iterations;
    // Backtracking (Armijo on |R|).
    auto try_step = [&](const Vector& d, double& alpha, double& nt) {
      alpha = 1.0;
      for (int ls = 0; ls < 12; ++ls, alpha *= 0.5) {
        xt = x_ + alpha * d;
        la_detail::Stopwatch sa;
        assemble(xt, false, false, true, nullptr, Rt);
        rep.seconds_assembly += sa.seconds();
        nt = constraints_.condense_vector(Rt).norm();
        if (std::isfinite(nt) && nt <= (1 - 1e-4 * alpha) * norm) return true;
      }
      return false;
    };
    double alpha = 1, nt = norm;
    const double step_size = inf_norm(dx), scale = std::max(inf_norm(x_), 1e-300);
    bool ok = try_step(dx, alpha, nt);
    if (!ok && !picard && !prm_.stokes) {
      dx = direction(true);
      ++rep.picard_iterations;
      ok = try_step(dx, alpha, nt);
    }
    if (!ok) {
      // No descent: at the round-off floor this is convergence, otherwise a failure.
      if (norm <= 1e-6 * norm0 || step_size <= 1e-10 * scale) {
        rep.converged = true;
        return;
      }
      throw SolverError("Newton stagnated at nonlinear iteration " + std::to_string(rep.iterations) + ": no step along the "
                        "Newton or Picard direction decreases the residual (|R| = " + fmt(norm) + ", " +
                        fmt(norm / norm0) + " of the initial); " + diagnose_stagnation());
    }
    x_ = xt;
    norm = nt;
    rep.residuals.push_back(norm);
    rep.step_lengths.push_back(alpha);
    if (!std::isfinite(norm)) throw SolverError("the residual became NaN/Inf; " + diagnose_stagnation());
    if (norm <= prm_.tolerance * norm0 || norm <= atol || (alpha == 1.0 && step_size <= 1e-10 * std::max(inf_norm(x_), 1e-300))) {
      rep.converged = true;
      return;
    }
  }
  std::string hist;
  for (size_t i = rep.residuals.size() > 6 ? rep.residuals.size() - 6 : 0; i < rep.residuals.size(); ++i)
    hist += (hist.empty() ? "" : ", ") + fmt(rep.residuals[i]);
  throw SolverError("Newton did not converge in " + std::to_string(prm_.max_iterations) + " iterations (last residuals " +
                    hist + "; initial " + fmt(norm0) + "); " + diagnose_stagnation());
}

NonlinearReport FluidSolver::newton() {
  NonlinearReport rep;
  const int max_rounds = 40;
  for (int round = 0;; ++round) {
    newton_loop(rep);
    if (!coupling_ || coupling_->nodes.empty()) break;
    rep.constraint_violation = coupling_->violation(velocity());
    if (coupling_prm_.kind != CouplingKind::Augmented || rep.constraint_violation <= 1e-9) break;
    if (round == max_rounds)
      throw SolverError("augmented coupling: " + std::to_string(max_rounds) + " Uzawa updates left a velocity mismatch of " +
                        fmt(rep.constraint_violation) + " on the solid; --relative-penalty " + fmt(coupling_prm_.relative_penalty) +
                        " is too large (use 1e-4 or smaller)");
    // Uzawa: Lambda += eps^-1 I M_f (v - g)
    const Eigen::MatrixXd v = velocity();
    for (size_t r = 0; r < coupling_->nodes.size(); ++r)
      coupling_->uzawa.row(Index(r)) +=
          coupling_->kappa[Index(r)] * (v.row(coupling_->nodes[r]) - coupling_->target.row(Index(r)));
    ++rep.uzawa_updates;
  }
  for (double r : rep.residuals)
    if (!std::isfinite(r)) throw SolverError("non-finite residual in the solution history");
  if (!x_.allFinite()) throw SolverError("the solution contains NaN/Inf");
  return rep;
}

std::string FluidSolver::diagnose_stagnation() const {
  const double re = max_cell_reynolds();
  std::string s = "largest cell Reynolds number rho|v|h/mu = " + fmt(re);
  if (!std::isfinite(re)) return s + ": the iterate blew up (try --picard 5, a smaller --time-step or transient stepping)";
  if (re > 2 && prm_.scheme == TimeScheme::Steady)
    return s + ": convection-dominated steady flow, refine the mesh (cell Reynolds number above ~50 rarely converges), "
               "try --picard 5 or time stepping (--time-step, --steps)";
  if (coupling_ && coupling_prm_.kind != CouplingKind::Multiplier && coupling_prm_.relative_penalty < 1e-10)
    return s + "; the coupling penalty (--relative-penalty " + fmt(coupling_prm_.relative_penalty) +
           ") may be at the round-off limit: try --coupling multiplier";
  return s + "; check the boundary conditions and the mesh quality";
}

double FluidSolver::max_cell_reynolds() const {
  double re = 0;
  for (const CellBlock& b : mesh_.cells) {
    if (cell_dim(b.type) != mesh_.dim) continue;
    for (Index r = 0; r < b.size(); ++r) {
      const NodeCoords X = cell_coordinates(mesh_, b, r);
      const double h = std::pow(element_measure(b.type, X), 1.0 / dim_);
      double vmax = 0;
      for (Index a = 0; a < b.conn.cols(); ++a)
        for (int i = 0; i < dim_; ++i) vmax = std::max(vmax, std::abs(value(x_, b.conn(r, a), i)));
      re = std::max(re, prm_.density * vmax * h / prm_.viscosity);
      if (!std::isfinite(vmax)) return INFINITY;
    }
  }
  return re;
}

// ---------------------------------------------------------------------------------------------
// 4. Steady and transient drivers.
NonlinearReport FluidSolver::solve_steady() {
  if (!setup_done_) throw std::logic_error("FluidSolver: setup() first");
  dt_ = 0, a0_ = a1_ = a2_ = 0;
  t_eval_ = time_;
  build_constraints(time_);
  constraints_.distribute(x_);
  NonlinearReport rep = newton();
  x_old_ = x_;
  return rep;
}

void FluidSolver::set_initial(const Eigen::MatrixXd& v, const Eigen::MatrixXd* v_old, const Eigen::VectorXd* p,
                              double time) {
  if (!setup_done_) throw std::logic_error("FluidSolver: setup() first");
  const Index n = mesh_.num_points();
  if (v.rows() != n || v.cols() < dim_) throw InputError("initial velocity has the wrong shape");
  if (v_old && (v_old->rows() != n || v_old->cols() < dim_)) throw InputError("velocity_old has the wrong shape");
  if (p && p->size() != n) throw InputError("initial pressure has the wrong size");
  x_.setZero(ndofs_);
  x_old_.setZero(ndofs_);
  for (Index k = 0; k < n; ++k) {
    if (node_index_[size_t(k)] < 0) continue;  // cut: no unknowns at this node
    for (int i = 0; i < dim_; ++i) {
      x_[dof(k, i)] = v(k, i);
      x_old_[dof(k, i)] = v_old ? (*v_old)(k, i) : v(k, i);
    }
    if (p) x_[dof(k, dim_)] = x_old_[dof(k, dim_)] = (*p)[k];
  }
  if (!x_.allFinite() || !x_old_.allFinite()) throw InputError("initial state contains NaN/Inf");
  have_history_ = v_old != nullptr;
  time_ = time;
  step_ = 0;
}

NonlinearReport FluidSolver::advance() {
  if (!setup_done_) throw std::logic_error("FluidSolver: setup() first");
  const double dt = prm_.time_step;
  if (!(dt > 0)) throw std::logic_error("FluidSolver::advance: time_step must be positive");
  x_old2_ = x_old_;  // v^{n-1}
  x_old_ = x_;       // v^n
  dt_ = dt;
  if (step_ == 0 && !have_history_)
    a0_ = 1.0, a1_ = -1.0, a2_ = 0.0;  // BDF1 start
  else
    a0_ = 1.5, a1_ = -2.0, a2_ = 0.5;  // BDF2
  // First Newton iterate: the velocity extrapolated linearly, 2 v^n - v^{n-1} (v^n on a BDF1 start,
  // where the two coincide), the pressure p^n: one or two Newton steps reach the time error, and a
  // restart from velocity_old (which carries no older pressure) starts from the same iterate.
  const int c = components();
  for (Index k = 0; k < ndofs_; ++k)
    if (k % c != dim_) x_[k] = 2.0 * x_old_[k] - x_old2_[k];
  t_eval_ = time_ + dt;
  build_constraints(t_eval_);
  constraints_.distribute(x_);
  NonlinearReport rep = newton();
  time_ = t_eval_;
  ++step_;
  return rep;
}

// ---------------------------------------------------------------------------------------------
// 5. Output helpers.
Eigen::MatrixXd FluidSolver::nodal_values(const Vector& x, int first, int count) const {
  const int c = components();
  const Index n = mesh_.num_points();
  Eigen::MatrixXd v(n, count);
  if (!cut_) {
    for (Index k = 0; k < n; ++k)
      for (int i = 0; i < count; ++i) v(k, i) = x[k * c + first + i];
    return v;
  }
  for (Index k = 0; k < n; ++k)
    for (int i = 0; i < count; ++i) v(k, i) = value(x, k, first + i);
  // Hanging nodes without unknowns (inside the rock): interpolated, as the mesh's constraints say
  // (chains: repeat; at most the depth of the chains).
  for (size_t pass = 0; pass < mesh_.constraints.size(); ++pass) {
    bool changed = false;
    for (const NodeConstraint& nc : mesh_.constraints) {
      if (node_index_[size_t(nc.node)] >= 0) continue;
      Eigen::RowVectorXd s = Eigen::RowVectorXd::Zero(count);
      for (size_t m = 0; m < nc.masters.size(); ++m) s += nc.weights[m] * v.row(nc.masters[m]);
      if (s != v.row(nc.node)) v.row(nc.node) = s, changed = true;
    }
    if (!changed) break;
  }
  return v;
}

Eigen::MatrixXd FluidSolver::nodal_velocity(const Vector& x) const { return nodal_values(x, 0, dim_); }

Vector FluidSolver::solution() const {
  const Eigen::MatrixXd v = nodal_values(x_, 0, components());
  Vector s(v.size());
  for (Index k = 0; k < v.rows(); ++k) s.segment(k * v.cols(), v.cols()) = v.row(k).transpose();
  return s;
}

void FluidSolver::cell_dofs(const CellBlock& b, Index row, std::vector<Index>& dofs) const {
  if (!cut_) return element_dofs(b, row, components(), dofs);
  const int c = components();
  const Index nn = b.conn.cols();
  dofs.resize(size_t(nn * c));
  for (Index a = 0; a < nn; ++a)
    for (int i = 0; i < c; ++i) dofs[size_t(a * c + i)] = dof(b.conn(row, a), i);
}

void FluidSolver::add_vector(Vector& R, const std::vector<Index>& dofs, const Eigen::VectorXd& Fe) {
  for (size_t i = 0; i < dofs.size(); ++i)
    if (dofs[i] >= 0) R[dofs[i]] += Fe[Index(i)];
}

void FluidSolver::add_matrix(SparseMatrix& J, const std::vector<Index>& dofs, const Eigen::MatrixXd& Ke) {
  if (std::all_of(dofs.begin(), dofs.end(), [](Index k) { return k >= 0; })) return add_element_matrix(J, dofs, Ke);
  std::vector<Index> keep, sub;
  for (size_t i = 0; i < dofs.size(); ++i)
    if (dofs[i] >= 0) keep.push_back(Index(i)), sub.push_back(dofs[i]);
  add_element_matrix(J, sub, Ke(keep, keep));
}

Eigen::MatrixXd FluidSolver::velocity_old() const { return nodal_velocity(step_ > 0 ? x_old_ : x_); }

Eigen::VectorXd FluidSolver::pressure() const { return nodal_values(x_, dim_, 1).col(0); }

Eigen::MatrixXd FluidSolver::fsi_multiplier() const {
  if (!coupling_) return Eigen::MatrixXd::Zero(mesh_.num_points(), dim_);
  return coupling_->multiplier(fluid_residual(), components());
}

Eigen::MatrixXd FluidSolver::solid_nodal_force() const {
  if (!coupling_) return {};
  return coupling_->solid_force(fsi_multiplier());
}

std::map<std::string, Eigen::Vector3d> FluidSolver::solid_region_forces() const {
  if (cut_) return cut_region_forces();
  if (!coupling_) return {};
  return coupling_->region_forces(solid_nodal_force());
}

}  // namespace fracfsi
