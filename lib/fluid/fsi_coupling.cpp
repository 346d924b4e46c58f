#include "fluid/fsi_coupling.hpp"

#include <algorithm>
#include <cmath>

#include "base/error.hpp"

namespace fracfsi {

const char* coupling_kind_name(CouplingKind k) {
  const char* names[] = {"augmented", "penalty", "multiplier", "cut"};
  return names[int(k)];
}

void CouplingParameters::check() const {
  if (!(threshold < 1) || !std::isfinite(threshold))
    throw InputError("--coupling-threshold must be a number < 1 (eq_indicator compares T 1 > t)");
  if (!(relative_penalty > 0) || !std::isfinite(relative_penalty))
    throw InputError("--relative-penalty must be a positive number");
  if (!(nitsche_penalty > 0) || !std::isfinite(nitsche_penalty))
    throw InputError("--nitsche-penalty must be a positive number");
  if (!(ghost_penalty_velocity >= 0) || !(ghost_penalty_pressure >= 0) || !std::isfinite(ghost_penalty_velocity) ||
      !std::isfinite(ghost_penalty_pressure))
    throw InputError("--ghost-penalty must be a number >= 0");
}

void FsiCoupling::setup(const Mesh& fluid, double rho, double mu, double dt, const Eigen::VectorXd& viscous_diag,
                        const Eigen::VectorXd& mass_diag) {
  dim = fluid.dim;
  const Index nf = fluid.num_points();
  const CsrMatrix& B = in.transfer.B;
  const CsrMatrix& D = in.transfer.D;
  if (!in.solid) throw std::invalid_argument("FsiCoupling: no solid mesh");
  const Index ns = in.solid->num_points();
  if (B.rows() != nf || B.cols() != ns)
    throw InputError("transfer operator B is " + std::to_string(B.rows()) + " x " + std::to_string(B.cols()) +
                     ", expected fluid nodes x solid nodes = " + std::to_string(nf) + " x " + std::to_string(ns) +
                     " (was it assembled from this solid to this fluid mesh?)");
  if (D.rows() != nf || D.cols() != nf)
    throw InputError("transfer operator D is " + std::to_string(D.rows()) + " x " + std::to_string(D.cols()) +
                     ", expected " + std::to_string(nf) + " x " + std::to_string(nf));
  prm.check();
  Eigen::MatrixXd u = in.solid_velocity;
  if (u.size() == 0) u = Eigen::MatrixXd::Zero(ns, dim);
  if (u.rows() != ns || u.cols() < dim) throw InputError("solid velocity has the wrong shape");
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(ns);
  const Eigen::VectorXd b1 = B * ones;
  const Eigen::MatrixXd bu = B * u.leftCols(dim);
  t_one = Eigen::VectorXd::Zero(nf);
  nodes.clear();
  index_of.assign(size_t(nf), -1);
  for (Index k = 0; k < nf; ++k) {
    const double dk = D.coeff(k, k);
    if (dk > 0) t_one[k] = b1[k] / dk;
    if (t_one[k] > prm.threshold && b1[k] > 0) {
      index_of[size_t(k)] = Index(nodes.size());
      nodes.push_back(k);
    }
  }
  const Index m = Index(nodes.size());
  dhat.resize(m);
  target.resize(m, dim);
  kappa.resize(m);
  uzawa = Eigen::MatrixXd::Zero(m, dim);
  const double inertial = dt > 0 ? rho / dt : 0.0;
  for (Index r = 0; r < m; ++r) {
    const Index k = nodes[size_t(r)];
    dhat[r] = b1[k];
    target.row(r) = bu.row(k) / b1[k];
    kappa[r] = (mu * viscous_diag[k] + inertial * mass_diag[k]) / prm.relative_penalty;
  }
}

double FsiCoupling::violation(const Eigen::MatrixXd& v) const {
  double err = 0, scale = 1e-300;
  for (size_t r = 0; r < nodes.size(); ++r) {
    const Index k = nodes[r];
    err = std::max(err, (v.row(k).head(dim) - target.row(Index(r))).cwiseAbs().maxCoeff());
    scale = std::max(scale, target.row(Index(r)).cwiseAbs().maxCoeff());
  }
  scale = std::max(scale, v.leftCols(dim).cwiseAbs().maxCoeff());
  return err / scale;
}

Eigen::MatrixXd FsiCoupling::multiplier(const Vector& fluid_residual, int components) const {
  const Index nf = Index(index_of.size());
  Eigen::MatrixXd lam = Eigen::MatrixXd::Zero(nf, dim);
  for (size_t r = 0; r < nodes.size(); ++r) {
    const Index k = nodes[r];
    for (int i = 0; i < dim; ++i) lam(k, i) = -fluid_residual[k * components + i] / dhat[Index(r)];
  }
  return lam;
}

Eigen::MatrixXd FsiCoupling::solid_force(const Eigen::MatrixXd& lambda) const {
  const CsrMatrix Bt = in.transfer.B.transpose();
  return Bt * lambda;
}

std::map<std::string, Eigen::Vector3d> FsiCoupling::region_forces(const Eigen::MatrixXd& f) const {
  std::map<std::string, Eigen::Vector3d> out;
  const Mesh& s = *in.solid;
  std::map<std::string, std::vector<Index>> regions = in.regions;
  if (regions.empty()) {
    std::vector<Index> all(size_t(s.num_cells()));
    for (Index c = 0; c < s.num_cells(); ++c) all[size_t(c)] = c;
    regions["solid"] = all;
  }
  // node -> number of regions holding it
  std::vector<std::vector<char>> member(regions.size(), std::vector<char>(size_t(s.num_points()), 0));
  std::vector<int> count(size_t(s.num_points()), 0);
  int ri = 0;
  for (const auto& [name, cells] : regions) {
    for (Index id : cells) {
      const auto [b, r] = s.locate_cell(id);
      const Connectivity& c = s.cells[b].conn;
      for (Index a = 0; a < c.cols(); ++a) member[size_t(ri)][size_t(c(r, a))] = 1;
    }
    for (Index p = 0; p < s.num_points(); ++p) count[size_t(p)] += member[size_t(ri)][size_t(p)];
    ++ri;
  }
  ri = 0;
  for (const auto& [name, cells] : regions) {
    Eigen::Vector3d F = Eigen::Vector3d::Zero();
    for (Index p = 0; p < s.num_points(); ++p)
      if (member[size_t(ri)][size_t(p)]) F.head(dim) += f.row(p).transpose() / double(count[size_t(p)]);
    out[name] = F;
    ++ri;
  }
  return out;
}

TransferOperator assemble_fsi_transfer(const Mesh& solid, const Mesh& fluid, const std::vector<std::string>& regions) {
  TransferOptions to;
  if (regions.size() <= 1) {
    if (regions.size() == 1) to.src_region = regions[0];
    return assemble_volume_transfer(solid, fluid, to);
  }
  TransferOperator t;
  for (const auto& r : regions) {
    to.src_region = r;
    TransferOperator op = assemble_volume_transfer(solid, fluid, to);
    if (t.B.size() == 0) t = std::move(op);
    else t.B += op.B;
  }
  return t;
}

}  // namespace fracfsi
