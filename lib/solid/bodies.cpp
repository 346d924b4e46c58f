#include "solid/bodies.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <numeric>

#include "base/error.hpp"

namespace fracfsi::solid {

namespace {

int find_root(std::vector<Index>& parent, Index i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return int(i);
}

// Rigid motions of a body in its own scaled frame: translations, then rotations about the centroid
// (x - c) / size, so that all columns are O(1). 2D: 3 modes, 3D: 6.
int num_modes(int dim) { return dim == 2 ? 3 : 6; }

Eigen::Matrix<double, 3, 6> modes_at(int dim, const Eigen::Vector3d& x, const Body& b) {
  Eigen::Matrix<double, 3, 6> R = Eigen::Matrix<double, 3, 6>::Zero();
  const Eigen::Vector3d r = (x - b.centroid) / b.size;
  R(0, 0) = R(1, 1) = 1;
  if (dim == 2) {
    R(0, 2) = -r.y();
    R(1, 2) = r.x();
  } else {
    R(2, 2) = 1;
    for (int k = 0; k < 3; ++k) R.col(3 + k) = Eigen::Vector3d::Unit(k).cross(r);
  }
  return R;
}

const char* mode_name(int dim, int k) {
  static const char* n2[] = {"translation x", "translation y", "rotation"};
  static const char* n3[] = {"translation x", "translation y", "translation z", "rotation x", "rotation y", "rotation z"};
  return dim == 2 ? n2[k] : n3[k];
}

}  // namespace

Bodies find_bodies(const Mesh& mesh) {
  const Index np = mesh.num_points();
  std::vector<Index> parent(static_cast<std::size_t>(np));
  std::iota(parent.begin(), parent.end(), Index(0));
  std::vector<char> used(std::size_t(np), 0);
  for (const CellBlock& b : mesh.cells)
    for (Index r = 0; r < b.size(); ++r) {
      const int r0 = find_root(parent, b.conn(r, 0));
      used[b.conn(r, 0)] = 1;
      for (Index a = 1; a < b.conn.cols(); ++a) {
        used[b.conn(r, a)] = 1;
        const int ra = find_root(parent, b.conn(r, a));
        if (ra != r0) parent[ra] = r0;
      }
    }
  Bodies out;
  out.node_body.assign(std::size_t(np), -1);
  std::vector<int> root_body(std::size_t(np), -1);
  std::vector<Eigen::Vector3d> lo, hi;
  std::vector<Index> count;
  for (Index p = 0; p < np; ++p) {
    if (!used[p]) continue;
    const int r = find_root(parent, p);
    if (root_body[r] < 0) {
      root_body[r] = out.size();
      out.list.emplace_back();
      lo.push_back(Eigen::Vector3d::Constant(1e300));
      hi.push_back(Eigen::Vector3d::Constant(-1e300));
      count.push_back(0);
    }
    const int b = root_body[r];
    out.node_body[p] = b;
    const Eigen::Vector3d x = mesh.points.row(p).transpose();
    out.list[b].centroid += x;
    lo[b] = lo[b].cwiseMin(x);
    hi[b] = hi[b].cwiseMax(x);
    ++count[b];
  }
  Index cell = 0;
  for (const CellBlock& b : mesh.cells)
    for (Index r = 0; r < b.size(); ++r, ++cell) out.list[out.node_body[b.conn(r, 0)]].cells.push_back(cell);
  for (int b = 0; b < out.size(); ++b) {
    Body& body = out.list[b];
    body.centroid /= double(count[b]);
    body.size = std::max((hi[b] - lo[b]).norm(), 1e-300);
    // the smallest region holding the body's first cell names it
    std::string region;
    std::size_t best = ~std::size_t(0);
    for (const auto& [name, ids] : mesh.regions)
      if (std::binary_search(ids.begin(), ids.end(), body.cells.front()) && ids.size() < best) {
        best = ids.size();
        region = name;
      }
    body.name = "body " + std::to_string(b + 1) + (region.empty() ? "" : " (region '" + region + "')");
  }
  return out;
}

void check_rigid_motions(const Mesh& mesh, const Bodies& bodies, const std::vector<ConstraintRow>& rows,
                         const std::vector<char>& has_dirichlet, const std::vector<char>& has_contact) {
  const int d = mesh.dim, m = num_modes(d), n = bodies.size() * m;
  // G = sum over unit-normalised rows of (row restricted to rigid motions)^T (...)
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n, n);
  std::vector<std::pair<int, Eigen::Matrix<double, 6, 1>>> parts;  // the row on each body it touches
  for (const ConstraintRow& c : rows) {
    parts.clear();
    double norm2 = 0;
    for (std::size_t j = 0; j < c.nodes.size(); ++j) {
      const int b = bodies.node_body[c.nodes[j]];
      if (b < 0) continue;
      const Eigen::Vector3d x = mesh.points.row(c.nodes[j]).transpose();
      const Eigen::Matrix<double, 6, 1> r = (c.coef[j].head(d).transpose() * modes_at(d, x, bodies.list[b]).topRows(d)).transpose();
      norm2 += c.coef[j].head(d).squaredNorm();
      auto it = std::find_if(parts.begin(), parts.end(), [b](const auto& p) { return p.first == b; });
      if (it == parts.end()) parts.push_back({b, r});
      else it->second += r;
    }
    if (!(norm2 > 0)) continue;
    for (const auto& [bi, ri] : parts)
      for (const auto& [bj, rj] : parts) G.block(bi * m, bj * m, m, m) += ri.head(m) * rj.head(m).transpose() / norm2;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(G);
  const Eigen::VectorXd& lam = eig.eigenvalues();
  const double tol = 1e-10 * std::max(1.0, lam.cwiseAbs().maxCoeff());
  std::vector<std::vector<std::string>> free_modes(bodies.size());
  for (int k = 0; k < n; ++k) {
    if (lam[k] > tol) continue;
    const Eigen::VectorXd v = eig.eigenvectors().col(k);
    for (int b = 0; b < bodies.size(); ++b) {
      const Eigen::VectorXd vb = v.segment(b * m, m);
      if (vb.norm() < 0.1) continue;
      int j;
      vb.cwiseAbs().maxCoeff(&j);
      auto& f = free_modes[b];
      if (std::find(f.begin(), f.end(), mode_name(d, j)) == f.end()) f.push_back(mode_name(d, j));
    }
  }
  std::string msg;
  for (int b = 0; b < bodies.size(); ++b) {
    if (free_modes[b].empty()) continue;
    std::string modes;
    for (const auto& s : free_modes[b]) modes += (modes.empty() ? "" : ", ") + s;
    msg += (msg.empty() ? "" : "; ") + bodies.list[b].name + " is not held against rigid motion (" + modes + " free: " +
           (!has_dirichlet[b] && !has_contact[b] ? "no Dirichlet boundary and no active contact"
            : !has_contact[b]                    ? "its Dirichlet conditions do not fix it and it has no active contact"
                                                 : "its Dirichlet conditions and active contact leave it free") +
           ")";
  }
  if (!msg.empty()) throw SolverError(msg);
}

}  // namespace fracfsi::solid
