#include "fsi/staggered_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "base/error.hpp"
#include "base/resources.hpp"
#include "fluid/cut_dofs.hpp"
#include "fluid/cut_force.hpp"
#include "io/mesh_io.hpp"
#include "io/operator_io.hpp"
#include "solid/mortar_pairs.hpp"
#include "transfer/cut_cells.hpp"
#include "transfer/refine_indicator.hpp"
#include "transfer/transfer.hpp"

namespace fracfsi {

namespace {

// |a - b| / |a| (Frobenius), 0 when both vanish, 1 when only a does not.
// |a - b| / max(|a|, floor) (Frobenius norms); 1 when both are 0 and a != b.
double relative_step(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double floor = 0) {
  const double na = std::max(a.norm(), floor), nd = (a - b).norm();
  if (na == 0) return nd == 0 ? 0.0 : 1.0;
  return nd / na;
}

}  // namespace

StaggeredSolver::StaggeredSolver(const FsiState& initial, solid::SolidSetup solid, FluidSetup fluid,
                                 StaggeredParameters prm)
    : state_(initial), solid_(std::move(solid)), fluid_(std::move(fluid)), prm_(prm) {}

// --- setup ------------------------------------------------------------------------------------
void StaggeredSolver::setup() {
  u_start_ = state_.displacement;
  if (!prm_.rigid)
    mortar_ = solid::assemble_contact_operators(state_.solid, solid_.pairs, "solid", solid_.search_distance);
  if (prm_.time_step > 0) {
    fluid_.prm.scheme = TimeScheme::BDF2;
    fluid_.prm.time_step = prm_.time_step;
    fluid_.prm.steps = 1;
  } else {
    fluid_.prm.scheme = TimeScheme::Steady;
  }
  if (cut_mode() && prm_.time_step > 0) {  // the fluid nodes active at the step start (BDF2 history)
    const CutCells cc = compute_cut_cells(state_.fluid, cut_solid(state_.displacement, state_.fluid));
    active_start_ = cut_dofs(state_.fluid, cc.state, {}).active;
    state_start_ = cc.state;
    fluid_volume_start_ = cc.fluid_volume;
  }
  // "time", "solid", "contact" and "flow" are the tool's decisions (app/model_decisions.hpp).
  if (!prm_.fluid) decisions.emplace_back("fluid", "none: dry contact, no fluid force");
}

// --- one solid solve (rows S of eq_discrete_system) -------------------------------------------
// Linear elasticity: K, the constraints and the mortar rows are those of the whole step, only the
// fluid force changes; one problem keeps them with its solver cache (solid/semismooth_newton.hpp)
// unless --no-solver-reuse.
void StaggeredSolver::solve_solid() {
  const auto t0 = std::chrono::steady_clock::now();
  if (contact_ && prm_.solver_reuse) {
    contact_->set_nodal_force(state_.fluid_force);  // B^T y_lambda of the previous fluid iterate
  } else {
    solid::LoadCase loads = solid_.loads;
    loads.nodal_force = state_.fluid_force;
    auto problem = std::make_unique<solid::ContactProblem>(state_.solid);
    problem->setup(solid_.materials, loads, solid_.pairs, mortar_);
    problem->assemble();
    if (!contact_)
      for (const auto& dec : solid::contact_decisions(problem->contact())) decisions.push_back(dec);
    ++reuse_.solid_setups;
    contact_ = std::move(problem);
  }
  reuse_.solid_setup_seconds += seconds_since(t0);
  const auto t1 = std::chrono::steady_clock::now();
  const solid::ContactSolverCache& cache = contact_->solver_cache();
  const int factorizations = cache.factorizations(), reused = cache.reused_factors(), analyses = cache.analyses();
  contact_->set_initial_displacement(state_.displacement);  // warm start: last iterate or step
  contact_->solve(solid_.newton);
  reuse_.solid_factorizations += cache.factorizations() - factorizations;
  reuse_.solid_reused_factors += cache.reused_factors() - reused;
  reuse_.solid_analyses += cache.analyses() - analyses;
  state_.displacement = contact_->displacement();
  reuse_.solid_solve_seconds += seconds_since(t1);
}

// --- one fluid solve (rows F and C) -----------------------------------------------------------
void StaggeredSolver::solve_fluid() {
  const int d = state_.solid.dim;
  // The immersed solid in its current configuration.
  deformed_ = state_.solid;
  deformed_.points.leftCols(d) += state_.displacement;
  FsiCouplingInput in;
  in.solid = &deformed_;
  for (const auto& [r, cells] : deformed_.regions) in.regions[r] = cells;
  // The fluid box follows the solid's extent (scenes whose solid fills the box: the loaded faces move,
  // and no fluid layer opens between them and the box): each axis mapped affinely onto the deformed
  // solid's bounding box.
  if (prm_.fluid_follows_solid) {
    const Eigen::RowVectorXd slo = deformed_.points.leftCols(d).colwise().minCoeff();
    const Eigen::RowVectorXd shi = deformed_.points.leftCols(d).colwise().maxCoeff();
    Mesh moved = state_.fluid;
    for (int c = 0; c < d; ++c) {
      const double lo = state_.fluid.points.col(c).minCoeff(), hi = state_.fluid.points.col(c).maxCoeff();
      if (!(hi > lo) || !(shi[c] > slo[c])) continue;
      moved.points.col(c) = ((state_.fluid.points.col(c).array() - lo) * ((shi[c] - slo[c]) / (hi - lo)) + slo[c]).matrix();
    }
    fluid_mesh_ = std::move(moved);
  } else {
    fluid_mesh_ = state_.fluid;
  }
  const auto t_setup = std::chrono::steady_clock::now();
  CutInput ci;
  if (cut_mode()) {
    deformed_ = cut_solid(state_.displacement, fluid_mesh_);
    ci.cells = compute_cut_cells(fluid_mesh_, deformed_);
    cut_seconds_ += ci.cells.seconds;
  }
  if (prm_.time_step > 0) in.solid_velocity = (state_.displacement - u_start_) / prm_.time_step;
  // The last iterate's solver (its mesh_ is fluid_mesh_, of the same topology): its pattern, partition
  // and linear solver go to the new one (FluidSolver::reuse_structures), unless --no-solver-reuse.
  std::unique_ptr<FluidSolver> previous = std::move(fluid_solver_);
  auto solver = std::make_unique<FluidSolver>(fluid_mesh_, fluid_.prm, fluid_.bc, fluid_.coupling);
  int analyses_before = 0;
  if (previous && prm_.solver_reuse) {
    solver->reuse_structures(*previous, !prm_.fluid_follows_solid);
    if (solver->reused_linear_solver()) analyses_before = solver->linear_info().symbolic_analyses;
  }
  previous.reset();
  if (cut_mode()) {  // the cut of the fluid mesh by the solid at x + u, recomputed every iteration
    ci.solid = &deformed_;
    ci.solid_velocity = in.solid_velocity;
    solver->set_cut(std::move(ci));
    solver->setup();
    if (history_.empty()) {  // the cut's figures of the first iterate (FluidSolver's own decisions)
      for (const auto& dec : solver->decisions()) decisions.push_back(dec);
      // Newton's absolute tolerance, unless set: 1e-14 of the residual of the zero state (the data's
      // scale). A later iterate, whose cut moved by round-off, then stops at once instead of creeping
      // at the round-off floor where no relative reduction is possible.
      if (fluid_.prm.absolute_tolerance == 0) {
        const double scale = solver->fluid_residual().norm();
        if (scale > 0 && std::isfinite(scale)) fluid_.prm.absolute_tolerance = 1e-14 * scale;
      }
    }
  } else {
    in.transfer = assemble_volume_transfer(deformed_, fluid_mesh_, TransferOptions{});
    solver->set_coupling(std::move(in));
    solver->setup();
  }
  reuse_.fluid_setup_seconds += seconds_since(t_setup);
  ++reuse_.fluid_solves;
  reuse_.fluid_setups += !(solver->reused_pattern() || solver->reused_partition());
  reuse_.fluid_linear_solvers += !solver->reused_linear_solver();
  // Start from the last iterate (steady) or from the step's history (BDF2).
  const bool have_v = state_.velocity.rows() == state_.fluid.num_points();
  const bool have_old = state_.velocity_old.rows() == state_.fluid.num_points();
  const bool have_p = state_.pressure.size() == state_.fluid.num_points();
  NonlinearReport rep;
  if (prm_.time_step > 0) {
    Eigen::MatrixXd v0 = have_v ? state_.velocity : Eigen::MatrixXd::Zero(state_.fluid.num_points(), d);
    Eigen::MatrixXd v_old = have_old ? state_.velocity_old : v0;
    if (cut_mode()) newly_active_ = fill_new_fluid_history(*solver, in.solid_velocity, v0, v_old);
    solver->set_initial(v0, have_old ? &v_old : nullptr, have_p ? &state_.pressure : nullptr,
                        state_.time);
    rep = solver->advance();
  } else {
    if (have_v) solver->set_initial(state_.velocity, nullptr, have_p ? &state_.pressure : nullptr);
    rep = solver->solve_steady();
  }
  fluid_log_ = FluidRunLog{};
  fluid_log_.add(rep, solver->time());
  if (!solver->reused_linear_solver()) analyses_before = 0;  // setup() dropped it: a new one
  reuse_.fluid_symbolic_analyses += solver->linear_info().symbolic_analyses - analyses_before;
  reuse_.fluid_factorizations += int(rep.linear_iterations.size());
  reuse_.fluid_linear_seconds += rep.seconds_linear;
  reuse_.fluid_seconds += seconds_since(t_setup);
  for (const auto& dec : solver->decisions())  // taken during the solve (a linear-solver fallback), once
    if (dec.first == "linear solver fallback" && std::find(decisions.begin(), decisions.end(), dec) == decisions.end())
      decisions.push_back(dec);
  fluid_summary_ = fracfsi::fluid_summary(*solver, fluid_.planes);
  if (cut_mode()) {  // the residual-based Nitsche force, distributed to the solid cells' nodes
    const CutForce cf = cut_solid_force(fluid_mesh_, *solver->cut_cells(), solver->velocity(), solver->pressure(),
                                        deformed_, in.solid_velocity,
                                        cut_force_settings(fluid_.prm, fluid_.coupling, prm_.time_step));
    state_.fluid_force = cf.nodal;
    cut_region_forces_ = cf.regions;
    measure_cut_mass(*solver);
  } else {
    state_.fluid_force = solver->solid_nodal_force();
  }
  if (prm_.fluid_follows_solid) state_.fluid.points = fluid_mesh_.points;  // the state keeps the current box
  fluid_solver_ = std::move(solver);
}

// --- one Reynolds solve (--flow reynolds): the fracture of the current contact solution, its force --------
void StaggeredSolver::solve_reynolds_flow() {
  reynolds_->solve(contact_->contact(), contact_->solution().active, state_.displacement);
  state_.fluid_force = reynolds_->solid_force(state_.solid, contact_->contact(), mortar_);
}

// --- the coupling iteration -------------------------------------------------------------------
bool StaggeredSolver::solve(const std::function<void(const CouplingIterate&)>& log) {
  // The step starts from the previous step's fluid (history kept for BDF2).
  const Eigen::MatrixXd v_step = state_.velocity, v_old_step = state_.velocity_old;
  const Eigen::VectorXd p_step = state_.pressure;
  state_.converged = false;  // until finish_step: an output written now is marked unconverged
  Eigen::MatrixXd u_prev = state_.displacement, v_prev = state_.velocity, r_prev;
  double omega = 1;
  for (int l = 1; l <= prm_.max_iterations; ++l) {
    const auto t0 = std::chrono::steady_clock::now();
    CouplingIterate it;
    it.iteration = l;
    // 1.-2. Fluid force to the solid; contact problem.
    if (!prm_.rigid) {
      solve_solid();
      it.solid_newton = contact_->solution().iterations;
      for (char a : contact_->solution().active) it.active += a;
      // Relaxation of the fixed point u = S(F(u)): r_l = S(F(u_l-1)) - u_l-1, u_l = u_l-1 + omega_l r_l,
      // Aitken's dynamic omega (Irons & Tuck 1969; Kuettler & Wall 2008, Comput. Mech. 43) clipped to
      // (0, 1] so that u_l stays a convex combination of admissible (non-penetrating) displacements.
      const Eigen::MatrixXd r = state_.displacement - u_prev;
      // Cut mode: relative to at least h_min of the fluid at every node. A displacement driven by the
      // fluid alone (an unloaded step: 1e-13 m on rough3) would otherwise have to reproduce to tol of
      // itself, below the cut's own noise in the force (the cut moves by round-off: docs/fsi.md
      // "Cut mode"); tol h_min is far below anything the cut resolves (it snaps at 1e-3 h_min).
      const double floor = cut_mode() ? shortest_cell_edge(state_.fluid) * std::sqrt(double(state_.displacement.rows())) : 0.0;
      it.step_solid = relative_step(state_.displacement, u_prev, floor);
      if (l == 1) {
        omega = 1;
      } else if (prm_.relaxation == Relaxation::Fixed) {
        omega = prm_.omega;
      } else if (prm_.relaxation == Relaxation::Aitken && r_prev.size() == r.size() && l > 1) {
        const Eigen::MatrixXd dr = r - r_prev;
        const double den = dr.squaredNorm();
        if (den > 0 && r_prev.squaredNorm() > 0)
          omega = std::clamp(-omega * (r_prev.cwiseProduct(dr)).sum() / den, 1e-4, 1.0);
      }
      r_prev = r;
      it.omega = omega;
      if (omega != 1) state_.displacement = u_prev + omega * r;
    }
    // Converged when the solid moved by <= tol and the fluid iterate, computed around the solid of
    // the previous iterate, had itself moved by <= tol: a further fluid solve would see the same solid.
    // Cut mode: the solid moving by <= tol suffices. u_l = S(F(u_l-1)) = u_l-1 to tol is the fixed
    // point, and the fluid iterate belongs to it; the cut of a solid moved by round-off is not the same
    // cut (pieces at the round-off tolerance come and go), so the fluid step stays at that noise
    // (5e-4 on rough3's CI step 2 with the solid at 1e-16) and would never reach tol.
    if (l > 1 && prm_.fluid && !prm_.rigid && it.step_solid <= prm_.tolerance &&
        (cut_mode() || history_.back().step_fluid <= prm_.tolerance)) {
      it.seconds = seconds_since(t0);
      history_.push_back(it);
      if (log) log(it);
      finish_step();
      return true;
    }
    // 3.-4. Solid velocity and configuration to the fluid; constrained fluid problem.
    Eigen::VectorXd p_reynolds_prev;
    if (reynolds_) {
      p_reynolds_prev = reynolds_->solution().pressure;
      solve_reynolds_flow();
    } else if (prm_.fluid) {
      if (prm_.time_step > 0) {  // every iteration restarts the BDF2 step from its history
        state_.velocity = v_step;
        state_.velocity_old = v_old_step;
        state_.pressure = p_step;
      }
      solve_fluid();
      it.fluid_newton = fluid_log_.step_iterations.empty() ? 0 : int(fluid_log_.step_iterations.back());
      state_.velocity = fluid_solver_->velocity();
      state_.pressure = fluid_solver_->pressure();
      if (prm_.time_step > 0) state_.velocity_old = v_step;
    }
    // 5. Relative step lengths.
    if (reynolds_)
      it.step_fluid = p_reynolds_prev.size() == reynolds_->solution().pressure.size()
                          ? relative_step(reynolds_->solution().pressure, p_reynolds_prev)
                          : 1.0;
    else
      it.step_fluid = prm_.fluid && v_prev.rows() == state_.velocity.rows() ? relative_step(state_.velocity, v_prev)
                      : prm_.fluid                                         ? 1.0
                                                                           : 0.0;
    it.seconds = seconds_since(t0);
    history_.push_back(it);
    if (log) log(it);
    u_prev = state_.displacement;
    v_prev = state_.velocity;
    // One-way problems need one pass; the first coupled iterate only sees the old fluid force.
    const bool one_way = prm_.rigid || !prm_.fluid;
    if (one_way || (l > 1 && std::max(it.step_solid, it.step_fluid) <= prm_.tolerance)) {
      finish_step();
      return true;
    }
  }
  decide_reuse();
  return false;
}

// The "solver reuse" line: what the step's coupling iterations built and what they kept.
void StaggeredSolver::decide_reuse() {
  const SolverReuse& r = reuse_;
  const int n = int(history_.size());
  std::string s = prm_.solver_reuse ? "kept across the coupling iterations (--no-solver-reuse: rebuilt)"
                                    : "none (--no-solver-reuse): rebuilt in every coupling iteration";
  if (!prm_.rigid && contact_)
    s += "; contact: " + std::to_string(r.solid_setups) + " stiffness/constraint set-up(s), " +
         std::to_string(r.solid_factorizations) + " factorisation(s), " + std::to_string(r.solid_reused_factors) +
         " Newton step(s) on the kept factor of their active set";
  if (r.fluid_solves > 0)
    s += "; fluid: " + std::to_string(r.fluid_setups) + " pattern/partition set-up(s) and " +
         std::to_string(r.fluid_linear_solvers) + " linear solver(s) for " + std::to_string(r.fluid_solves) +
         " solve(s), " + std::to_string(r.fluid_symbolic_analyses) + " symbolic analysis(es) for " +
         std::to_string(r.fluid_factorizations) + " factorisation(s)";
  s += " in " + std::to_string(n) + " iteration(s)";
  decisions.emplace_back("solver reuse", s);
}

void StaggeredSolver::finish_step() {
  decide_reuse();
  state_.converged = true;
  state_.step += 1;
  state_.load = prm_.load;
  if (prm_.time_step > 0) {
    state_.time += prm_.time_step;
    state_.time_step = prm_.time_step;
  }
}

// --- aperture statistics per fracture plane -------------------------------------------------------
std::vector<PlaneStats> StaggeredSolver::plane_stats() const {
  std::vector<PlaneStats> out;
  if (!contact_) return out;
  const auto& cs = contact_->contact();
  const auto& sol = contact_->solution();
  out.resize(cs.pairs.size());
  for (std::size_t p = 0; p < cs.pairs.size(); ++p) out[p].name = cs.pairs[p].name();
  const Eigen::VectorXd gap = contact_->deformed_gap();
  for (std::size_t k = 0; k < cs.nodes.size(); ++k) {
    const auto& c = cs.nodes[k];
    PlaneStats& s = out[std::size_t(c.pair)];
    s.area += c.weight;
    s.mean_aperture += c.weight * std::max(gap[c.node], 0.0);
    if (sol.active[k]) s.contact_fraction += c.weight;
    s.max_penetration = std::max(s.max_penetration, -gap[c.node]);
  }
  for (auto& s : out)
    if (s.area > 0) {
      s.mean_aperture /= s.area;
      s.contact_fraction /= s.area;
    }
  return out;
}

// --- output -----------------------------------------------------------------------------------
void StaggeredSolver::output(h5::File& f) const {
  const int d = state_.solid.dim;
  // the solid: contact results (displacement, contact_pressure, active, gap, von_mises, /results)
  if (contact_) contact_->output(f);
  write_fsi_state(f, state_, /*displacement=*/!contact_);
  write_field(f, point_field("displacement_old", u_start_, "m"));
  if (fluid_solver_) write_fluid_output(f, *fluid_solver_, fluid_log_, fluid_summary_, "/fluid");
  if (reynolds_ && reynolds_->solution().pressure.size()) reynolds_->output(f);
  // the coupling iteration
  std::vector<double> ss, sf, sn, fn, act, secs, om;
  for (const auto& it : history_) {
    ss.push_back(it.step_solid), sf.push_back(it.step_fluid), sn.push_back(it.solid_newton);
    fn.push_back(it.fluid_newton), act.push_back(double(it.active)), secs.push_back(it.seconds);
    om.push_back(it.omega);
  }
  write_result(f, "coupling/iterations", {double(history_.size())}, "1");
  write_result(f, "coupling/step_solid", ss, "1");
  write_result(f, "coupling/step_fluid", sf, "1");
  write_result(f, "coupling/solid_newton_iterations", sn, "1");
  write_result(f, "coupling/fluid_newton_iterations", fn, "1");
  write_result(f, "coupling/active_nodes", act, "1");
  write_result(f, "coupling/seconds", secs, "s");
  write_result(f, "coupling/relaxation", om, "1");
  // What the iterations built and kept (SolverReuse; --no-solver-reuse rebuilds it all).
  const SolverReuse& r = reuse_;
  write_result(f, "coupling/reuse/enabled", {prm_.solver_reuse ? 1.0 : 0.0}, "1");
  write_result(f, "coupling/reuse/solid_setups", {double(r.solid_setups)}, "1");
  write_result(f, "coupling/reuse/solid_analyses", {double(r.solid_analyses)}, "1");
  write_result(f, "coupling/reuse/solid_factorizations", {double(r.solid_factorizations)}, "1");
  write_result(f, "coupling/reuse/solid_reused_factors", {double(r.solid_reused_factors)}, "1");
  write_result(f, "coupling/reuse/fluid_solves", {double(r.fluid_solves)}, "1");
  write_result(f, "coupling/reuse/fluid_setups", {double(r.fluid_setups)}, "1");
  write_result(f, "coupling/reuse/fluid_linear_solvers", {double(r.fluid_linear_solvers)}, "1");
  write_result(f, "coupling/reuse/fluid_symbolic_analyses", {double(r.fluid_symbolic_analyses)}, "1");
  write_result(f, "coupling/reuse/fluid_factorizations", {double(r.fluid_factorizations)}, "1");
  write_result(f, "coupling/reuse/solid_setup_seconds", {r.solid_setup_seconds}, "s");
  write_result(f, "coupling/reuse/solid_solve_seconds", {r.solid_solve_seconds}, "s");
  write_result(f, "coupling/reuse/fluid_setup_seconds", {r.fluid_setup_seconds}, "s");
  write_result(f, "coupling/reuse/fluid_linear_seconds", {r.fluid_linear_seconds}, "s");
  write_result(f, "coupling/reuse/fluid_seconds", {r.fluid_seconds}, "s");
  write_result(f, "load", {prm_.load}, "1");
  const char* area_units = d == 3 ? "m^2" : "m";
  for (const PlaneStats& p : plane_stats()) {
    write_result(f, "plane/" + p.name + "/mean_aperture", {p.mean_aperture}, "m");
    write_result(f, "plane/" + p.name + "/contact_fraction", {p.contact_fraction}, "1");
    write_result(f, "plane/" + p.name + "/area", {p.area}, area_units);
    write_result(f, "plane/" + p.name + "/max_penetration", {p.max_penetration}, "m");
  }
  if (cut_mode()) {  // docs/fsi.md "Cut mode"
    for (const auto& [name, F] : cut_region_forces_)
      write_result(f, "cut/region_force/" + name, std::vector<double>(F.data(), F.data() + d), "N");
    write_result(f, "cut/seconds", {cut_seconds_}, "s");
    if (prm_.time_step > 0) {
      const char* rate = d == 3 ? "m^3/s" : "m^2/s";
      write_result(f, "cut/newly_active_nodes", {double(newly_active_)}, "1");
      write_result(f, "cut/changed_cells", {double(cut_mass_.changed_cells)}, "1");
      write_result(f, "cut/outflow", {cut_mass_.outflow}, rate);
      write_result(f, "cut/volume_rate", {cut_mass_.volume_rate}, rate);
      write_result(f, "cut/wall_flux", {cut_mass_.wall_flux}, rate);
      write_result(f, "cut/mass_balance", {cut_mass_.outflow + cut_mass_.volume_rate}, rate);
    }
  }
  const Eigen::VectorXd total = state_.fluid_force.colwise().sum().transpose();
  write_result(f, "fluid_force_total", std::vector<double>(total.data(), total.data() + total.size()), "N");
}

}  // namespace fracfsi
