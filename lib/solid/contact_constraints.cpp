#include "solid/contact_constraints.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "base/error.hpp"
#include "fe/geometry.hpp"
#include "fe/lagrange.hpp"
#include "mesh/lookup.hpp"
#include "mesh/orientation.hpp"

namespace fracfsi::solid {

ContactPair parse_contact_pair(const std::string& text) {
  const auto c = text.find(':');
  if (c == std::string::npos || c == 0 || c + 1 == text.size() || text.find(':', c + 1) != std::string::npos)
    throw UsageError("option '--contact': expected MORTAR:NONMORTAR (two boundary names), got '" + text + "'");
  ContactPair p{text.substr(0, c), text.substr(c + 1)};
  if (p.mortar == p.nonmortar) throw UsageError("option '--contact': mortar and non-mortar boundary are the same");
  return p;
}

ContactSystem make_contact_system(const Mesh& mesh, const std::vector<ContactPair>& pairs,
                                  const std::vector<MortarOperator>& ops, const DirichletBC& bc) {
  const int d = mesh.dim;
  ContactSystem cs;
  cs.pairs = pairs;
  // 1. The rows of every pair. A node that is non-mortar in several pairs (a fracture face split into
  //    parts facing different bodies) gets one merged row: D_kk, B_k., D_kk g_k and D_kk n_k are
  //    integrals over the node's support and add up over the parts (the dual basis is facet-local).
  std::vector<ContactNode> rows;
  std::map<Index, std::size_t> row_of;  // non-mortar node -> rows
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const MortarOperator& op = ops[p];
    const Index n = Index(op.nonmortar_nodes.size());
    Index found = 0;
    for (Index k = 0; k < n; ++k) found += op.projected.empty() || op.projected[k];
    if (found == 0)
      throw SolverError("contact pair '" + pairs[p].name() + "': the projection of the non-mortar boundary '" +
                        pairs[p].nonmortar + "' found no facet of the mortar boundary '" + pairs[p].mortar +
                        "' (are the boundaries facing each other within the search distance?)");
    for (Index k = 0; k < n; ++k) {
      ContactNode c;
      c.pair = int(p);
      c.node = op.nonmortar_nodes[k];
      c.normal = op.normals.row(k).transpose();
      c.gap = op.gap[k];
      c.weight = op.D[k];
      if (!op.projected.empty() && !op.projected[k]) c.weight = 0;  // no image: contributes its measure only
      for (CsrMatrix::InnerIterator it(op.T, k); it; ++it)
        if (it.value() != 0) {
          c.mortar_nodes.push_back(op.mortar_nodes[it.col()]);
          c.T.push_back(it.value());
        }
      auto [pos, fresh] = row_of.emplace(c.node, rows.size());
      if (fresh) {
        c.normal *= op.D[k];
        c.gap *= c.weight;
        for (double& t : c.T) t *= c.weight;
        c.weight = op.D[k];
        rows.push_back(std::move(c));
        continue;
      }
      ContactNode& r = rows[pos->second];  // merge (sums of D-weighted quantities)
      r.normal += op.D[k] * c.normal;
      r.gap += c.weight * c.gap;
      for (std::size_t a = 0; a < c.T.size(); ++a) {
        const auto at = std::find(r.mortar_nodes.begin(), r.mortar_nodes.end(), c.mortar_nodes[a]);
        if (at == r.mortar_nodes.end()) {
          r.mortar_nodes.push_back(c.mortar_nodes[a]);
          r.T.push_back(c.weight * c.T[a]);
        } else {
          r.T[std::size_t(at - r.mortar_nodes.begin())] += c.weight * c.T[a];
        }
      }
      r.weight += op.D[k];
      ++cs.merged;
    }
  }
  // 2. Normalise; drop rim rows and rows without a free component aligned with the normal.
  std::map<Index, int> mortar_pair;  // node -> pair
  for (ContactNode& c : rows) {
    if (c.mortar_nodes.empty() || !(c.weight > 0)) continue;
    c.gap /= c.weight;
    for (double& t : c.T) t /= c.weight;
    c.normal.normalize();
    // Rows whose support is projected only in part have sum_i T_ki != 1: they do not reproduce rigid
    // translations, and their dual-weighted gap (psi_k changes sign) is meaningless. Such nodes lie at the
    // rim of the mortar image; they carry no constraint.
    double row_sum = 0;
    for (double t : c.T) row_sum += t;
    if (std::abs(row_sum - 1) > 1e-3) {
      cs.partial.push_back(c.node);
      continue;
    }
    for (Index m : c.mortar_nodes) mortar_pair.emplace(m, c.pair);
    // the component solved for when active: most aligned with n_k among the free ones
    double best = 0;
    for (int comp = 0; comp < d; ++comp)
      if (!bc.values().count(c.node * d + comp) && std::abs(c.normal[comp]) > best) {
        best = std::abs(c.normal[comp]);
        c.component = comp;
      }
    if (best < 1e-6) {
      cs.dropped.push_back(c.node);
      continue;
    }
    cs.nodes.push_back(std::move(c));
  }
  for (const ContactNode& c : cs.nodes) {
    auto it = mortar_pair.find(c.node);
    if (it != mortar_pair.end())
      throw InputError("node " + std::to_string(c.node) + " is non-mortar in contact pair '" +
                       pairs[c.pair].name() + "' and mortar in '" + pairs[it->second].name() +
                       "' (choose the pairs' sides so that no node is both)");
  }
  return cs;
}

std::vector<std::pair<std::string, std::string>> contact_decisions(const ContactSystem& cs) {
  std::vector<std::pair<std::string, std::string>> d;
  if (!cs.dropped.empty())
    d.emplace_back("contact at prescribed nodes", std::to_string(cs.dropped.size()) +
                   " non-mortar nodes whose normal displacement is prescribed carry no contact constraint");
  if (!cs.partial.empty())
    d.emplace_back("contact at the rim", std::to_string(cs.partial.size()) +
                   " non-mortar nodes whose support projects only partly onto the mortar side (|sum_i T_ki - 1| > 1e-3) "
                   "carry no contact constraint");
  if (cs.merged > 0)
    d.emplace_back("contact rows merged", std::to_string(cs.merged) +
                   " non-mortar nodes shared by several pairs carry one merged constraint (docs/contact.md)");
  return d;
}

Eigen::VectorXd mortar_reaction(const ContactSystem& cs, int dim, const Eigen::VectorXd& f) {
  Eigen::VectorXd F = Eigen::VectorXd::Zero(f.size());
  for (const ContactNode& c : cs.nodes)
    for (std::size_t j = 0; j < c.mortar_nodes.size(); ++j)
      for (int comp = 0; comp < dim; ++comp) F[c.mortar_nodes[j] * dim + comp] -= c.T[j] * f[c.node * dim + comp];
  return F;
}

MortarOperator matching_mortar(const Mesh& mesh, const std::string& mortar, const std::string& nonmortar,
                               double tolerance) {
  const int d = mesh.dim;
  MortarOperator op;
  const std::vector<Index>& nonmortar_facets = boundary_facets(mesh, nonmortar);
  op.nonmortar_nodes = facet_nodes(mesh, nonmortar_facets);
  op.mortar_nodes = facet_nodes(mesh, boundary_facets(mesh, mortar));
  const Index ns = Index(op.nonmortar_nodes.size()), nm = Index(op.mortar_nodes.size());
  std::map<Index, Index> row_of;
  for (Index k = 0; k < ns; ++k) row_of[op.nonmortar_nodes[k]] = k;
  // lumped nodal areas D_kk = int phi_k and area-weighted normals
  op.D = Eigen::VectorXd::Zero(ns);
  op.normals = Eigen::MatrixXd::Zero(ns, 3);
  const std::vector<double> sign = outward_signs(mesh, nonmortar_facets);
  for (std::size_t i = 0; i < nonmortar_facets.size(); ++i) {
    const auto [b, r] = mesh.locate_facet(nonmortar_facets[i]);
    const CellBlock& fb = mesh.facets[b];
    const NodeCoords X = cell_coordinates(mesh, fb, r);
    const double area = element_measure(fb.type, X);
    const Eigen::Vector3d n = sign[i] * facet_normal(fb.type, X, reference_centroid(fb.type));
    for (Index a = 0; a < fb.conn.cols(); ++a) {
      const Index k = row_of.at(fb.conn(r, a));
      op.D[k] += area / double(fb.conn.cols());
      op.normals.row(k) += area * n.transpose();
    }
  }
  op.gap = Eigen::VectorXd::Zero(ns);
  op.projected.assign(std::size_t(ns), 0);
  double size = 0;
  for (Index j = 0; j < nm; ++j) size = std::max(size, mesh.points.row(op.mortar_nodes[j]).norm());
  std::vector<Eigen::Triplet<double, std::int64_t>> trip;
  for (Index k = 0; k < ns; ++k) {
    op.normals.row(k).normalize();
    const Eigen::Vector3d n = op.normals.row(k).transpose();
    const Eigen::Vector3d x = mesh.points.row(op.nonmortar_nodes[k]).transpose();
    // the mortar node on the normal line through x (tangential distance ~ 0), nearest along n
    Index best = -1;
    double best_gap = 0;
    for (Index j = 0; j < nm; ++j) {
      const Eigen::Vector3d y = mesh.points.row(op.mortar_nodes[j]).transpose();
      const Eigen::Vector3d dx = y - x;
      const double g = dx.dot(n);
      if ((dx - g * n).norm() > tolerance * std::max(size, 1.0)) continue;
      if (best < 0 || std::abs(g) < std::abs(best_gap)) best = j, best_gap = g;
    }
    if (best < 0) continue;
    op.projected[k] = 1;
    op.gap[k] = best_gap;
    trip.emplace_back(k, best, 1.0);
  }
  (void)d;
  op.T.resize(ns, nm);
  op.T.setFromTriplets(trip.begin(), trip.end());
  op.B = op.T;
  for (Index k = 0; k < ns; ++k) op.B.row(k) *= op.D[k];
  return op;
}

}  // namespace fracfsi::solid
