// Segment-based dual mortar assembly (Puso & Laursen 2004; Popp, Gee & Wall 2009 for the common
// plane; dual multipliers after Wohlmuth 2000): every non-mortar facet S defines a plane (its
// centroid and outward unit normal n_S); mortar facets facing S are projected onto that plane,
// clipped against S in 2D (Sutherland-Hodgman, lib/geom) and integrated there. A quadrature
// point x on S maps to the mortar point y = x + s n_S on the mortar facet's plane
// (Φ̂ of eq_contact_phi along n_S); s is the gap integrand.
#include "transfer/mortar.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>

#include "base/error.hpp"
#include "base/parallel.hpp"
#include "base/resources.hpp"
#include "fe/quadrature.hpp"
#include "geom/polygon.hpp"
#include "geom/search.hpp"
#include "geom/simplex_quadrature.hpp"
#include "mesh/lookup.hpp"
#include "mesh/orientation.hpp"
#include "transfer/cell_evaluator.hpp"
#include "transfer/rank_distribution.hpp"
#include "transfer/sparse_accumulator.hpp"

namespace fracfsi {

namespace {

using Clock = std::chrono::steady_clock;

// One boundary facet with its geometry.
struct Facet {
  CellType type;
  int nn;
  Index nodes[4];
  NodeCoords X;             // nn x sdim
  Eigen::Vector3d c, n;     // centroid, outward unit normal
  Eigen::Vector3d t1, t2;   // tangents (t2 unused in 2D)
  geom::Aabb box;
};

Eigen::Vector3d point3(const Mesh& m, Index node) { return m.points.row(node).transpose(); }

// The facets of a boundary with their geometry; outward normals from mesh/orientation.
std::vector<Facet> boundary_facets_of(const Mesh& m, const std::string& name, const std::string& side) {
  const std::vector<Index>& ids = boundary_facets(m, name, side + " side");
  if (ids.empty()) throw InputError(side + " boundary '" + name + "' is empty");
  for (Index f : ids) {
    const CellType t = m.facets[size_t(m.locate_facet(f).first)].type;
    if (cell_dim(t) != m.dim - 1)
      throw InputError(side + " boundary '" + name + "' holds " + cell_type_name(t) + " facets in a " +
                       std::to_string(m.dim) + "D mesh");
  }
  const std::vector<double> sign = outward_signs(m, ids);
  std::vector<Facet> out;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    auto [b, r] = m.locate_facet(ids[i]);
    const CellBlock& blk = m.facets[size_t(b)];
    Facet F;
    F.type = blk.type;
    F.nn = nodes_per_cell(blk.type);
    for (int a = 0; a < F.nn; ++a) F.nodes[a] = blk.conn(r, a);
    F.X = cell_coordinates(m, blk, r);
    F.c = Eigen::Vector3d::Zero();
    for (int a = 0; a < F.nn; ++a) F.c += point3(m, F.nodes[a]) / F.nn;
    F.n = sign[i] * facet_normal(F.type, F.X, reference_centroid(F.type));
    if (m.dim == 2) {
      F.n.z() = 0;
      F.t1 = Eigen::Vector3d(-F.n.y(), F.n.x(), 0);
    } else {
      F.t1 = (point3(m, F.nodes[1]) - point3(m, F.nodes[0]));
      F.t1 -= F.t1.dot(F.n) * F.n;
      F.t1.normalize();
      F.t2 = F.n.cross(F.t1);
    }
    for (int a = 0; a < F.nn; ++a) {
      const Eigen::Vector3d p = point3(m, F.nodes[a]);
      F.box.add({p.x(), p.y(), p.z()});
    }
    out.push_back(F);
  }
  return out;
}

std::vector<Index> sorted_nodes(const std::vector<Facet>& fs) {
  std::vector<Index> n;
  for (const auto& F : fs) n.insert(n.end(), F.nodes, F.nodes + F.nn);
  std::sort(n.begin(), n.end());
  n.erase(std::unique(n.begin(), n.end()), n.end());
  return n;
}

Index local(const std::vector<Index>& sorted, Index node) {
  return Index(std::lower_bound(sorted.begin(), sorted.end(), node) - sorted.begin());
}

// D_kk += int_S phi_k and the nodal normals += int_S phi_k n_S over the whole facet S.
void add_lumped_weights(const Facet& F, MortarOperator& op, ShapeVector& Ns) {
  const QuadratureRule q = rule(F.type, 4);
  NodeMatrix dN;
  for (Index p = 0; p < q.size(); ++p) {
    const Eigen::Vector3d xi = q.points.row(p).transpose();
    shape_values(F.type, xi, Ns);
    shape_gradients(F.type, xi, dN);
    const double jw = q.weights(p) * jacobian_determinant(jacobian(F.X, dN.topRows(F.nn)));
    for (int k = 0; k < F.nn; ++k) {
      const Index r = local(op.nonmortar_nodes, F.nodes[k]);
      op.D(r) += jw * Ns(k);
      op.normals.row(r) += jw * Ns(k) * F.n.transpose();
    }
  }
}

// G projected onto S's plane along n_S and clipped against S (in S's plane frame, s2): the
// overlap measure and quadrature points of degree q0 on the overlap (qp, replaced).
double clip_on_plane(const Facet& F, const Facet& G, const geom::Vec2* s2, const Mesh& mm, int dim, int q0,
                     std::vector<geom::QuadPoint>& qp, geom::Triangle2* tris) {
  qp.clear();
  double area = 0;
  if (dim == 3) {
    geom::Vec2 g2[4];
    for (int a = 0; a < G.nn; ++a) {
      const Eigen::Vector3d d = point3(mm, G.nodes[a]) - F.c;
      g2[a] = {d.dot(F.t1), d.dot(F.t2)};
    }
    geom::Polygon2 poly;
    area = geom::clip_convex(s2, F.nn, g2, G.nn, poly);
    if (area > 0) {
      const int nt = geom::triangulate(poly, tris);
      geom::append_quadrature(tris, size_t(nt), q0, qp);
    }
  } else {
    double a0 = std::min(s2[0].x, s2[1].x), a1 = std::max(s2[0].x, s2[1].x);
    double b[2];
    for (int a = 0; a < 2; ++a) b[a] = (point3(mm, G.nodes[a]) - F.c).dot(F.t1);
    const double lo = std::max(a0, std::min(b[0], b[1])), hi = std::min(a1, std::max(b[0], b[1]));
    if (hi > lo + 1e-14 * (a1 - a0)) {
      area = hi - lo;
      const geom::SimplexRule& r = geom::line_rule(q0);
      for (int p = 0; p < r.size(); ++p)
        qp.push_back({{lo + r.bary[size_t(2 * p + 1)] * (hi - lo), 0, 0}, r.w[size_t(p)] * (hi - lo)});
    }
  }
  return area;
}

// Over the overlap's quadrature points x (S's plane frame) with images y = x + s n_S on G:
// Bloc_ki = int psi_k phi^G_i(y), gloc_k = int psi_k s, mloc_k = int phi_k. es, em: reinit on S, G.
// False if no point lies within reach.
bool integrate_pair(const Facet& F, const Facet& G, const Eigen::MatrixXd& A, const std::vector<geom::QuadPoint>& qp,
                    double reach, int dim, CellEvaluator& es, CellEvaluator& em, ShapeVector& Ns, ShapeVector& Nm,
                    Eigen::MatrixXd& Bloc, Eigen::VectorXd& gloc, Eigen::VectorXd& mloc) {
  const double cosang = F.n.dot(G.n);
  bool any = false;
  Bloc = Eigen::MatrixXd::Zero(F.nn, G.nn);
  gloc = Eigen::VectorXd::Zero(F.nn), mloc = Eigen::VectorXd::Zero(F.nn);
  for (const auto& p : qp) {
    const Eigen::Vector3d x = F.c + p.x.x * F.t1 + (dim == 3 ? Eigen::Vector3d(p.x.y * F.t2) : Eigen::Vector3d::Zero());
    const double s = (G.c - x).dot(G.n) / cosang;  // x + s n_S lies on G's plane
    if (std::abs(s) > reach) continue;
    const Eigen::Vector3d y = x + s * F.n;
    es.values(x, Ns);
    em.values(y, Nm);
    Eigen::VectorXd psi = A * Ns.head(F.nn);
    Bloc.noalias() += p.w * psi * Nm.head(G.nn).transpose();
    gloc += p.w * s * psi;
    mloc += p.w * Ns.head(F.nn);
    any = true;
  }
  return any;
}

}  // namespace

MortarOperator assemble_mortar(const Mesh& mm, const Mesh& sm, const MortarOptions& opt) {
  if (mm.dim != sm.dim) throw InputError("mortar: the two meshes differ in dimension");
  const int dim = sm.dim;
  MortarOperator op;
  auto t0 = Clock::now();
  const double cpu_start = thread_cpu_seconds();
  const std::vector<Facet> S = boundary_facets_of(sm, opt.nonmortar_boundary, "non-mortar");
  const std::vector<Facet> M = boundary_facets_of(mm, opt.mortar_boundary, "mortar");
  op.nonmortar_nodes = sorted_nodes(S);
  op.mortar_nodes = sorted_nodes(M);
  const Index ns = Index(op.nonmortar_nodes.size()), nm = Index(op.mortar_nodes.size());

  // Search distance: how far along the normal a mortar facet may lie.
  geom::Aabb all;
  for (const auto& F : S) all.add(F.box);
  for (const auto& F : M) all.add(F.box);
  const double reach = opt.search_distance > 0 ? opt.search_distance : 0.5 * all.diameter();
  std::vector<geom::Aabb> mboxes;
  for (const auto& F : M) mboxes.push_back(F.box);
  const geom::AabbTree tree(mboxes);
  // Under MPI: this rank's non-mortar facets, a spatial block balanced by candidate pairs.
  std::vector<Index> mine;
  const bool distributed = mpi_size() > 1;
  if (distributed)
    mine = share_items(
        Index(S.size()), [&](Index i) { return 0.5 * (S[std::size_t(i)].box.lo + S[std::size_t(i)].box.hi); },
        [&](Index i) {
          long long n = 0;
          tree.for_each(S[std::size_t(i)].box.padded(0.0, reach), [&](Index) { ++n; });
          return n;
        });
  op.stats.seconds_search += seconds_since(t0);

  SparseAccumulator Bacc(ns, nm);
  op.D = Eigen::VectorXd::Zero(ns);
  op.gap = Eigen::VectorXd::Zero(ns);
  op.normals = Eigen::MatrixXd::Zero(ns, 3);
  op.projected.assign(size_t(ns), 0);
  Eigen::VectorXd proj_measure = Eigen::VectorXd::Zero(ns);
  CellEvaluator es, em;
  ShapeVector Ns, Nm;
  std::vector<Index> cand;
  std::vector<geom::QuadPoint> qp;
  geom::Triangle2 tris[geom::kMaxPolygonVertices];
  double t_int = 0, t_asm = 0;

  const Index nloop = distributed ? Index(mine.size()) : Index(S.size());
  for (Index fi = 0; fi < nloop; ++fi) {
    const Facet& F = S[std::size_t(distributed ? mine[std::size_t(fi)] : fi)];
    auto ta = Clock::now();
    const int q0 = opt.quadrature_order >= 0 ? opt.quadrature_order : 2 * cell_dim(F.type) + 1;
    // 1. Dual coefficients, D and the nodal normals from the whole facet.
    const Eigen::MatrixXd A = dual_coefficients(F.type, F.X, 2 * (is_simplex(F.type) ? 1 : 2) + 2);
    add_lumped_weights(F, op, Ns);
    es.reinit(F.type, F.X);
    t_asm += seconds_since(ta);

    // 2. Candidate mortar facets: boxes within reach of S along its normal.
    auto ts = Clock::now();
    geom::Aabb q = F.box.padded(0.0, reach);
    cand.clear();
    tree.query(q, cand);
    op.stats.seconds_search += seconds_since(ts);

    // S in its plane frame.
    geom::Vec2 s2[4];
    for (int a = 0; a < F.nn; ++a) {
      const Eigen::Vector3d d = point3(sm, F.nodes[a]) - F.c;
      s2[a] = {d.dot(F.t1), dim == 3 ? d.dot(F.t2) : 0.0};
    }
    for (Index ci : cand) {
      const Facet& G = M[size_t(ci)];
      ++op.stats.candidate_pairs;
      if (F.n.dot(G.n) >= -1e-3) continue;  // only facets facing S
      // 3. Project G onto S's plane along n_S and clip.
      auto ti = Clock::now();
      const double area = clip_on_plane(F, G, s2, mm, dim, q0, qp, tris);
      t_int += seconds_since(ti);
      if (!(area > 0)) continue;
      // 4. Integrate psi_k (phi^M_i o Φ̂), psi_k s over the clipped region.
      ta = Clock::now();
      em.reinit(G.type, G.X);
      Eigen::MatrixXd Bloc;
      Eigen::VectorXd gloc, mloc;
      if (integrate_pair(F, G, A, qp, reach, dim, es, em, Ns, Nm, Bloc, gloc, mloc)) {
        ++op.stats.intersecting_pairs;
        op.stats.overlap_measure += area;
        for (int k = 0; k < F.nn; ++k) {
          const Index r = local(op.nonmortar_nodes, F.nodes[k]);
          op.gap(r) += gloc(k);
          proj_measure(r) += mloc(k);
          for (int i = 0; i < G.nn; ++i) Bacc.add(r, local(op.mortar_nodes, G.nodes[i]), Bloc(k, i));
        }
      }
      t_asm += seconds_since(ta);
    }
  }

  // 5. Finish (under MPI: the ranks' parts summed, the same on every rank): T_C = D^-1 B, g_k = D^-1 int psi_k s,
  // unit nodal normals.
  auto ta = Clock::now();
  op.B = Bacc.finish();
  const double t_work = seconds_since(t0), cpu_work = thread_cpu_seconds() - cpu_start;
  if (distributed) {
    sum_over_ranks(op.B);
    for (Eigen::VectorXd* v : {&op.D, &op.gap, &proj_measure}) sum_over_ranks(v->data(), std::size_t(v->size()));
    sum_over_ranks(op.normals.data(), std::size_t(op.normals.size()));
  }
  op.T = op.B;
  for (Index r = 0; r < ns; ++r) {
    const double d = op.D(r);
    for (CsrMatrix::InnerIterator it(op.T, r); it; ++it) it.valueRef() /= d;
    op.gap(r) /= d;
    const double len = op.normals.row(r).norm();
    if (len > 0) op.normals.row(r) /= len;
    op.projected[size_t(r)] = proj_measure(r) > 1e-12 * d;
  }
  t_asm += seconds_since(ta);
  op.stats.seconds_intersection = t_int;
  op.stats.seconds_assembly = t_asm;
  reduce_stats(op.stats, t_work, cpu_work, seconds_since(t0));
  return op;
}

}  // namespace fracfsi
