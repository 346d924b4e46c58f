#include "solid/contact_problem.hpp"

#include <algorithm>

#include "base/error.hpp"
#include "io/mesh_io.hpp"
#include "io/operator_io.hpp"
#include "solid/elasticity.hpp"

namespace fracfsi::solid {

ContactProblem::ContactProblem(const Mesh& mesh) : mesh_(mesh), dim_(mesh.dim) {
  if (dim_ != 2 && dim_ != 3) throw InputError("solid mesh must be 2D or 3D");
}

// --- setup ------------------------------------------------------------------------------------
void ContactProblem::setup(const MaterialMap& materials, const LoadCase& loads, const std::vector<ContactPair>& pairs,
                           const std::vector<MortarOperator>& mortar) {
  if (materials.size() != mesh_.num_cells()) throw std::invalid_argument("ContactProblem: material map size");
  if (mortar.size() != pairs.size()) throw std::invalid_argument("ContactProblem: one mortar operator per pair");
  materials_ = materials;
  loads_ = loads;
  bodies_ = find_bodies(mesh_);
  bc_ = dirichlet_conditions(mesh_, loads_);
  contact_ = make_contact_system(mesh_, pairs, mortar, bc_);
  cache_.clear();
}

// --- assemble ---------------------------------------------------------------------------------
void ContactProblem::assemble() {
  K_ = assemble_stiffness(mesh_, *materials_);
  f_ = external_forces(mesh_, loads_);
  cache_.clear();
}

void ContactProblem::set_nodal_force(const Eigen::MatrixXd& force) {
  if (K_.rows() == 0) throw std::logic_error("ContactProblem::set_nodal_force: assemble() first");
  loads_.nodal_force = force;
  f_ = external_forces(mesh_, loads_);
}

// --- solve ------------------------------------------------------------------------------------
void ContactProblem::check_supports(const std::vector<char>& active) const {
  std::vector<ConstraintRow> rows;
  std::vector<char> has_dirichlet(static_cast<std::size_t>(bodies_.size()), 0), has_contact(std::size_t(bodies_.size()), 0);
  for (const auto& [dof, v] : bc_.values()) {
    ConstraintRow r;
    r.nodes = {dof / dim_};
    r.coef = {Eigen::Vector3d::Unit(int(dof % dim_))};
    const int b = bodies_.node_body[r.nodes[0]];
    if (b >= 0) has_dirichlet[b] = 1;
    rows.push_back(std::move(r));
  }
  for (std::size_t k = 0; k < contact_.nodes.size(); ++k) {
    if (!active[k]) continue;
    const ContactNode& c = contact_.nodes[k];
    ConstraintRow r;
    r.nodes.push_back(c.node);
    r.coef.push_back(c.normal);
    for (std::size_t j = 0; j < c.mortar_nodes.size(); ++j) {
      r.nodes.push_back(c.mortar_nodes[j]);
      r.coef.push_back(-c.T[j] * c.normal);
    }
    for (Index p : r.nodes)
      if (bodies_.node_body[p] >= 0) has_contact[bodies_.node_body[p]] = 1;
    rows.push_back(std::move(r));
  }
  check_rigid_motions(mesh_, bodies_, rows, has_dirichlet, has_contact);
}

void ContactProblem::set_initial_displacement(const Eigen::MatrixXd& u) {
  if (u.size() == 0) {
    initial_u_.resize(0);
    return;
  }
  if (u.rows() != mesh_.num_points() || u.cols() != dim_)
    throw std::invalid_argument("ContactProblem::set_initial_displacement: expected " +
                                std::to_string(mesh_.num_points()) + " x " + std::to_string(dim_) + ", got " +
                                std::to_string(u.rows()) + " x " + std::to_string(u.cols()));
  initial_u_.resize(u.rows() * dim_);
  for (Index p = 0; p < u.rows(); ++p)
    for (int c = 0; c < dim_; ++c) initial_u_[p * dim_ + c] = u(p, c);
}

void ContactProblem::solve(const NewtonOptions& opt, const StepLog& log) {
  std::vector<char> initial;
  if (initial_u_.size() > 0) initial = active_set_from_displacement(contact_, dim_, initial_u_);
  solution_ = solve_contact(K_, f_, bc_, contact_, dim_, opt, initial,
                            [this](const std::vector<char>& a) { check_supports(a); }, log, &cache_);
  postprocess();
}

void ContactProblem::postprocess() {
  const ContactSolution& s = solution_;
  // contact force vector F_c: -mu_k n_k on non-mortar node k, +T_ki mu_k n_k on mortar node i
  // (mortar_reaction, which fsi/reynolds_coupling also spreads the Reynolds pressure with)
  Vector Fc = Vector::Zero(f_.size());
  pairs_.assign(contact_.pairs.size(), PairResult{});
  for (std::size_t p = 0; p < contact_.pairs.size(); ++p) pairs_[p].name = contact_.pairs[p].name();
  for (std::size_t k = 0; k < contact_.nodes.size(); ++k) {
    const ContactNode& c = contact_.nodes[k];
    PairResult& pr = pairs_[c.pair];
    const double mu = s.mu[k];
    ++pr.nodes;
    pr.max_penetration = pr.nodes == 1 ? s.jump[k] - c.gap : std::max(pr.max_penetration, s.jump[k] - c.gap);
    if (!s.active[k]) continue;
    ++pr.active;
    pr.area += c.weight;
    pr.force -= mu * c.normal;
    pr.max_pressure = std::max(pr.max_pressure, mu / c.weight);
    for (int comp = 0; comp < dim_; ++comp) Fc[c.node * dim_ + comp] -= mu * c.normal[comp];
  }
  Fc += mortar_reaction(contact_, dim_, Fc);
  // reactions: K u - f - F_c summed over the prescribed dofs of each Dirichlet boundary
  const Vector support = -s.residual - Fc;
  reactions_.clear();
  for (const DisplacementSpec& d : loads_.displace) {
    Reaction r;
    r.boundary = d.boundary;
    for (Index p : boundary_nodes(mesh_, d.boundary))
      for (int comp = 0; comp < dim_; ++comp)
        if (d.fixed[comp]) r.force[comp] += support[p * dim_ + comp];
    auto it = std::find_if(reactions_.begin(), reactions_.end(), [&](const Reaction& x) { return x.boundary == r.boundary; });
    if (it == reactions_.end()) reactions_.push_back(r);
    else it->force = r.force;  // a boundary given twice: the last specification counts
  }
}

// --- output -----------------------------------------------------------------------------------
Eigen::MatrixXd ContactProblem::displacement() const {
  Eigen::MatrixXd U(mesh_.num_points(), dim_);
  for (Index p = 0; p < mesh_.num_points(); ++p)
    for (int c = 0; c < dim_; ++c) U(p, c) = solution_.u[p * dim_ + c];
  return U;
}

Eigen::VectorXd ContactProblem::contact_pressure() const {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(mesh_.num_points());
  for (std::size_t k = 0; k < contact_.nodes.size(); ++k)
    v[contact_.nodes[k].node] = solution_.mu[k] / contact_.nodes[k].weight;
  return v;
}

Eigen::VectorXd ContactProblem::active_indicator() const {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(mesh_.num_points());
  for (std::size_t k = 0; k < contact_.nodes.size(); ++k) v[contact_.nodes[k].node] = solution_.active[k];
  return v;
}

Eigen::VectorXd ContactProblem::constrained_indicator() const {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(mesh_.num_points());
  for (const ContactNode& c : contact_.nodes) v[c.node] = 1;
  return v;
}

Eigen::VectorXd ContactProblem::deformed_gap() const {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(mesh_.num_points());
  for (std::size_t k = 0; k < contact_.nodes.size(); ++k)
    v[contact_.nodes[k].node] = contact_.nodes[k].gap - solution_.jump[k];
  return v;
}

Eigen::VectorXd ContactProblem::von_mises_stress() const {
  return von_mises(cell_stress(mesh_, *materials_, solution_.u));
}

void ContactProblem::output(h5::File& f) const {
  auto point_field = [&](const std::string& name, const Eigen::MatrixXd& v, const std::string& units) {
    Field fld;
    fld.name = name;
    fld.location = Location::Point;
    fld.units = units;
    fld.values = v;
    write_field(f, fld);
  };
  point_field("displacement", displacement(), "m");
  point_field("contact_pressure", contact_pressure(), "Pa");
  point_field("active", active_indicator(), "1");
  point_field("gap", deformed_gap(), "m");
  point_field("constrained", constrained_indicator(), "1");
  Field vm;
  vm.name = "von_mises";
  vm.location = Location::Cell;
  vm.units = "Pa";
  vm.values = von_mises_stress();
  write_field(f, vm);

  const std::string force_units = dim_ == 2 ? "N/m" : "N", area_units = dim_ == 2 ? "m" : "m^2";
  auto vec = [&](const Eigen::Vector3d& v) { return std::vector<double>(v.data(), v.data() + dim_); };
  for (const PairResult& p : pairs_) {
    write_result(f, "contact_force/" + p.name, vec(p.force), force_units);
    write_result(f, "contact_area/" + p.name, {p.area}, area_units);
    write_result(f, "active_nodes/" + p.name, {double(p.active)}, "1");
    write_result(f, "max_pressure/" + p.name, {p.max_pressure}, "Pa");
    write_result(f, "max_penetration/" + p.name, {p.max_penetration}, "m");
  }
  for (const Reaction& r : reactions_) write_result(f, "reaction/" + r.boundary, vec(r.force), force_units);
  write_result(f, "newton_iterations", {double(solution_.iterations)}, "1");
  std::vector<double> sizes, secs;
  for (const NewtonStep& s : solution_.history) sizes.push_back(double(s.active)), secs.push_back(s.seconds);
  write_result(f, "newton_active_set_size", sizes, "1");
  write_result(f, "newton_step_seconds", secs, "s");
}

}  // namespace fracfsi::solid
