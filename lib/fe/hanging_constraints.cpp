#include "fe/hanging_constraints.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "base/error.hpp"

namespace fracfsi {

bool DofConstraints::add_line(Index dof, std::vector<std::pair<Index, double>> entries, double inhomogeneity,
                              bool overwrite) {
  if (!overwrite && lines_.count(dof)) return false;
  for (const auto& [m, w] : entries)
    if (m == dof) throw std::invalid_argument("DofConstraints: dof " + std::to_string(dof) + " constrained to itself");
  lines_[dof] = Line{std::move(entries), inhomogeneity};
  closed_ = false;
  return true;
}

void DofConstraints::add_mesh_constraints(const Mesh& mesh, int components, int first, int count) {
  if (count < 0) count = components - first;
  if (first < 0 || first + count > components) throw std::invalid_argument("DofConstraints: bad component range");
  for (const NodeConstraint& nc : mesh.constraints) {
    if (nc.masters.size() != nc.weights.size())
      throw InputError("mesh constraint of node " + std::to_string(nc.node) + ": masters and weights differ in size");
    for (int c = first; c < first + count; ++c) {
      std::vector<std::pair<Index, double>> e;
      for (size_t k = 0; k < nc.masters.size(); ++k) e.emplace_back(nc.masters[k] * components + c, nc.weights[k]);
      add_line(nc.node * components + c, std::move(e), 0.0, true);
    }
  }
}

bool DofConstraints::masterless() const {
  for (const auto& [d, l] : lines_)
    if (!l.entries.empty()) return false;
  return true;
}

void DofConstraints::close() {
  // Repeated substitution; a chain longer than the number of lines means a cycle.
  for (Index pass = 0;; ++pass) {
    bool changed = false;
    for (auto& [dof, line] : lines_) {
      bool has_constrained = false;
      for (const auto& e : line.entries)
        if (lines_.count(e.first)) has_constrained = true;
      if (!has_constrained) continue;
      changed = true;
      std::map<Index, double> acc;
      double g = line.inhomogeneity;
      for (const auto& [m, w] : line.entries) {
        const auto it = lines_.find(m);
        if (it == lines_.end()) {
          acc[m] += w;
          continue;
        }
        g += w * it->second.inhomogeneity;
        for (const auto& [m2, w2] : it->second.entries) acc[m2] += w * w2;
      }
      if (acc.count(dof))
        throw InputError("constraints form a cycle through dof " + std::to_string(dof) +
                         " (a node constrained to itself through its masters)");
      line.entries.assign(acc.begin(), acc.end());
      line.inhomogeneity = g;
    }
    if (!changed) break;
    if (pass > static_cast<Index>(lines_.size()))
      throw InputError("constraints form a cycle (a hanging node constrained to itself through its masters)");
  }
  constrained_.assign(lines_.empty() ? 0 : size_t(lines_.rbegin()->first) + 1, 0);
  for (const auto& [dof, line] : lines_) constrained_[size_t(dof)] = 1;
  closed_ = true;
}

void DofConstraints::require_closed(const char* who) const {
  if (!closed_) throw std::logic_error(std::string("DofConstraints::") + who + ": call close() first");
}

namespace {

double mean_free_diagonal(const SparseMatrix& A, const std::map<Index, DofConstraints::Line>& lines) {
  double sum = 0;
  Index n = 0;
  for (int j = 0; j < A.outerSize(); ++j) {
    if (lines.count(j)) continue;
    for (SparseMatrix::InnerIterator it(A, j); it; ++it)
      if (it.row() == j && it.value() != 0) sum += std::abs(it.value()), ++n;
  }
  return n > 0 && sum > 0 ? sum / double(n) : 1.0;
}

}  // namespace

double DofConstraints::condense(SparseMatrix& A, Vector& b, bool homogeneous) const {
  require_closed("condense");
  const Index n = A.rows();
  if (A.cols() != n || b.size() != n) throw std::invalid_argument("DofConstraints::condense: size mismatch");
  for (const auto& [d, l] : lines_)
    if (d < 0 || d >= n) throw std::out_of_range("DofConstraints::condense: dof " + std::to_string(d) + " out of range");
  const double s = mean_free_diagonal(A, lines_);
  std::vector<char> fixed(size_t(n), 0);
  for (const auto& [d, l] : lines_) fixed[size_t(d)] = 1;

  if (!homogeneous) {
    Vector g = Vector::Zero(n);
    for (const auto& [d, l] : lines_) g[d] = l.inhomogeneity;
    b -= A * g;
  }
  if (masterless()) {
    // Zero constrained rows and columns, keep the pattern, s on the diagonal.
    A.makeCompressed();
    std::vector<char> has_diag(size_t(n), 0);
    for (int j = 0; j < A.outerSize(); ++j)
      for (SparseMatrix::InnerIterator it(A, j); it; ++it) {
        const Index i = it.row();
        if (!fixed[size_t(i)] && !fixed[size_t(j)]) continue;
        if (i == j) {
          it.valueRef() = s;
          has_diag[size_t(i)] = 1;
        } else {
          it.valueRef() = 0.0;
        }
      }
    for (const auto& [d, l] : lines_)
      if (!has_diag[size_t(d)]) A.coeffRef(d, d) = s;
    A.makeCompressed();
    for (const auto& [d, l] : lines_) b[d] = 0.0;
    return s;
  }
  b = condense_vector(b);
  // P: identity on free dofs; constrained rows carry the weights, constrained columns are empty.
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(size_t(n) + lines_.size() * 4);
  for (Index i = 0; i < n; ++i)
    if (!fixed[size_t(i)]) t.emplace_back(int(i), int(i), 1.0);
  for (const auto& [d, l] : lines_)
    for (const auto& [m, w] : l.entries) t.emplace_back(int(d), int(m), w);
  SparseMatrix P(n, n);
  P.setFromTriplets(t.begin(), t.end());
  SparseMatrix AP = A * P;
  SparseMatrix Pt = P.transpose();
  A = Pt * AP;
  std::vector<Eigen::Triplet<double>> dt;
  for (const auto& [d, l] : lines_) dt.emplace_back(int(d), int(d), s);
  SparseMatrix Dc(n, n);
  Dc.setFromTriplets(dt.begin(), dt.end());
  A += Dc;
  A.makeCompressed();
  return s;
}

Vector DofConstraints::condense_vector(const Vector& r) const {
  require_closed("condense_vector");
  Vector out = r;
  for (const auto& [d, l] : lines_) {
    const double rc = r[d];
    for (const auto& [m, w] : l.entries) out[m] += w * rc;
  }
  for (const auto& [d, l] : lines_) out[d] = 0.0;
  return out;
}

void DofConstraints::distribute(Vector& x, bool homogeneous) const {
  require_closed("distribute");
  for (const auto& [d, l] : lines_) {
    double v = homogeneous ? 0.0 : l.inhomogeneity;
    for (const auto& [m, w] : l.entries) v += w * x[m];
    x[d] = v;
  }
}

void DofConstraints::add_condensed_element_matrix(SparseMatrix& A, const std::vector<Index>& dofs,
                                                  const Eigen::MatrixXd& Ke) const {
  require_closed("add_condensed_element_matrix");
  if (!A.isCompressed()) throw std::logic_error("add_condensed_element_matrix: matrix must be compressed");
  const Index n = Index(dofs.size());
  auto line = [&](Index dof) -> const Line* {
    return size_t(dof) < constrained_.size() && constrained_[size_t(dof)] ? &lines_.at(dof) : nullptr;
  };
  // The (dof, weight) pairs each local dof stands for: itself if free, its masters if constrained.
  thread_local std::vector<std::pair<Index, double>> ex;
  thread_local std::vector<Index> start;
  ex.clear(), start.assign(size_t(n) + 1, 0);
  double diag_sum = 0, all_sum = 0;
  Index free = 0;
  for (Index i = 0; i < n; ++i) {
    const double dii = std::abs(Ke(i, i));
    all_sum += dii;
    if (const Line* l = line(dofs[size_t(i)])) ex.insert(ex.end(), l->entries.begin(), l->entries.end());
    else ex.emplace_back(dofs[size_t(i)], 1.0), diag_sum += dii, ++free;
    start[size_t(i) + 1] = Index(ex.size());
  }
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  double* val = A.valuePtr();
  auto add = [&](Index r, Index c, double v) {
    const int* begin = inner + outer[c];
    const int* end = inner + outer[c + 1];
    const int* it = std::lower_bound(begin, end, static_cast<int>(r));
    if (it == end || *it != r) throw std::logic_error("add_condensed_element_matrix: entry not in the sparsity pattern");
    val[it - inner] += v;
  };
  for (Index j = 0; j < n; ++j)
    for (Index b = start[size_t(j)]; b < start[size_t(j) + 1]; ++b)
      for (Index i = 0; i < n; ++i)
        for (Index a = start[size_t(i)]; a < start[size_t(i) + 1]; ++a)
          add(ex[size_t(a)].first, ex[size_t(b)].first, ex[size_t(a)].second * ex[size_t(b)].second * Ke(i, j));
  const double s = free > 0 && diag_sum > 0 ? diag_sum / double(free) : (all_sum > 0 ? all_sum / double(n) : 1.0);
  for (Index i = 0; i < n; ++i)
    if (line(dofs[size_t(i)])) add(dofs[size_t(i)], dofs[size_t(i)], s);
}

std::vector<std::vector<Index>> DofConstraints::node_masters(Index num_nodes, int components) const {
  require_closed("node_masters");
  std::vector<std::vector<Index>> m(static_cast<size_t>(num_nodes));
  for (const auto& [d, l] : lines_) {
    auto& v = m[size_t(d / components)];
    for (const auto& [dof, w] : l.entries)
      if (dof / components != d / components) v.push_back(dof / components);
  }
  for (auto& v : m) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  }
  return m;
}

}  // namespace fracfsi
