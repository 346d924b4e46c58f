#include "fsi/reynolds_coupling.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "base/error.hpp"
#include "fe/assembly.hpp"
#include "io/operator_io.hpp"
#include "reynolds/contact_gap_field.hpp"
#include "reynolds/fracture_network.hpp"
#include "reynolds/reynolds_output.hpp"
#include "reynolds/reynolds_solver.hpp"

namespace fracfsi {

ReynoldsCoupling::ReynoldsCoupling(const Mesh& solid, const std::vector<solid::ContactPair>& pairs,
                                   const std::string& source)
    : solid_(&solid), pairs_(pairs), source_(source) {
  if (pairs.empty()) throw InputError(source + ": --flow reynolds needs the fractures: --contact MORTAR:NONMORTAR pairs");
  // Each non-mortar boundary as route (b) builds it (reynolds/contact_gap_field), its "aperture" the solid
  // node numbers: the merged surface's corner apertures then name each triangle corner's solid node.
  Eigen::VectorXd ids(solid.num_points());
  for (Index n = 0; n < solid.num_points(); ++n) ids[n] = double(n);
  const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(solid.num_points(), solid.dim);
  std::vector<std::pair<std::string, FractureSurface>> planes;
  for (const auto& p : pairs) planes.emplace_back(p.nonmortar, gap_surface(solid, ids, zero, p.nonmortar, source));
  const double size = (solid.points.colwise().maxCoeff() - solid.points.colwise().minCoeff()).maxCoeff();
  surface_ = merge_fracture_planes(planes, 1e-9 * std::max(size, 1e-300));
  const CellBlock& tri = surface_.mesh.cell_block();
  corner_node_.resize(tri.size(), 3);
  node_solid_.assign(std::size_t(surface_.mesh.num_points()), {});
  for (Index t = 0; t < tri.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const Index n = Index(std::llround(surface_.corner_aperture(t, k)));
      corner_node_(t, k) = int(n);
      auto& list = node_solid_[std::size_t(tri.conn(t, k))];
      if (std::find(list.begin(), list.end(), n) == list.end()) list.push_back(n);
    }
  neighbours_.assign(std::size_t(surface_.mesh.num_points()), {});
  for (Index t = 0; t < tri.size(); ++t)
    for (int k = 0; k < 3; ++k)
      for (int l = 0; l < 3; ++l) {
        auto& nb = neighbours_[std::size_t(tri.conn(t, k))];
        if (l != k && std::find(nb.begin(), nb.end(), tri.conn(t, l)) == nb.end()) nb.push_back(tri.conn(t, l));
      }
}

void ReynoldsCoupling::solve(const solid::ContactSystem& cs, const std::vector<char>& active, const Eigen::MatrixXd& u) {
  // 1. The solid's nodal fields as solve-contact writes them: the deformed normal gap g_k - n_k . [u]_k
  //    of each contact row, active, constrained (docs/contact.md).
  const Index ns = u.rows();
  Eigen::VectorXd gap = Eigen::VectorXd::Zero(ns), act = Eigen::VectorXd::Zero(ns), row = Eigen::VectorXd::Zero(ns);
  for (std::size_t k = 0; k < cs.nodes.size(); ++k) {
    const solid::ContactNode& c = cs.nodes[k];
    row[c.node] = 1;
    act[c.node] = active[k] ? 1 : 0;
    Eigen::Vector3d jump = Eigen::Vector3d::Zero();
    for (int d = 0; d < u.cols(); ++d) jump[d] = u(c.node, d);
    for (std::size_t j = 0; j < c.mortar_nodes.size(); ++j)
      for (int d = 0; d < u.cols(); ++d) jump[d] -= c.T[j] * u(c.mortar_nodes[j], d);
    gap[c.node] = c.gap - c.normal.dot(jump);
  }
  // 2. The surface at x + u with its apertures by route (b) itself (reynolds/contact_gap_field: nodes
  //    without a row take their neighbours' aperture, reynolds/gap_extension), so that solve-reynolds on
  //    the written state sees the same surface; the topology is the constructor's.
  std::vector<std::string> nonmortars;
  for (const auto& p : pairs_) nonmortars.push_back(p.nonmortar);
  const FractureSurface now = contact_gap_surface(*solid_, gap, act, row, u, nonmortars, source_);
  if (now.mesh.num_points() != surface_.mesh.num_points() || now.corner_aperture.rows() != surface_.corner_aperture.rows())
    throw SolverError(source_ + ": the fracture surfaces merged differently in the deformed configuration (" +
                      std::to_string(now.mesh.num_points()) + " nodes against " +
                      std::to_string(surface_.mesh.num_points()) + " at rest)");
  surface_.aperture = now.aperture;
  surface_.corner_aperture = now.corner_aperture;
  surface_.mesh.points = now.mesh.points;
  rowless_ = 0;
  for (Index i = 0; i < surface_.mesh.num_points(); ++i) {
    bool has = false;
    for (Index n : node_solid_[std::size_t(i)]) has |= row[n] > 0.5;
    rowless_ += !has;
  }
  // 3. The Reynolds solve.
  solution_ = solve_reynolds(surface_, conditions.prm, conditions.bc, source_);
}

HydraulicAperture ReynoldsCoupling::hydraulic() const {
  return hydraulic_aperture(surface_, conditions.prm, conditions.bc, solution_);
}

solid::ContactSystem ReynoldsCoupling::rowless_transfer(const Mesh& solid, const solid::ContactSystem& cs,
                                                        const std::vector<MortarOperator>& ops) const {
  using Row = std::pair<std::vector<Index>, std::vector<double>>;  // mortar nodes, weights (sum 1)
  std::map<Index, Row> rows;
  for (const solid::ContactNode& c : cs.nodes) rows[c.node] = {c.mortar_nodes, c.T};
  // 1. Their rows of the mortar operators, scaled to sum 1 (the part of the support that projects).
  for (const MortarOperator& op : ops)
    for (Index k = 0; k < Index(op.nonmortar_nodes.size()); ++k) {
      const Index n = op.nonmortar_nodes[std::size_t(k)];
      if (rows.count(n)) continue;
      Row r;
      double sum = 0;
      for (CsrMatrix::InnerIterator it(op.T, k); it; ++it)
        if (it.value() != 0) r.first.push_back(op.mortar_nodes[std::size_t(it.col())]), r.second.push_back(it.value()), sum += it.value();
      if (!(sum > 0)) continue;
      for (double& t : r.second) t /= sum;
      rows[n] = std::move(r);
    }
  // 2. Nodes with no image at all: the mean row of their surface neighbours', layer by layer.
  for (bool grew = true; grew;) {
    grew = false;
    std::map<Index, Row> layer;
    for (std::size_t i = 0; i < node_solid_.size(); ++i)
      for (Index n : node_solid_[i]) {
        if (rows.count(n)) continue;
        std::map<Index, double> mean;
        int count = 0;
        for (Index j : neighbours_[i])
          for (Index m : node_solid_[std::size_t(j)]) {
            const auto it = rows.find(m);
            if (it == rows.end()) continue;
            for (std::size_t a = 0; a < it->second.first.size(); ++a) mean[it->second.first[a]] += it->second.second[a];
            ++count;
          }
        if (!count) continue;
        Row& r = layer[n];
        for (const auto& [m, w] : mean) r.first.push_back(m), r.second.push_back(w / count);
      }
    for (auto& [n, r] : layer) rows[n] = std::move(r), grew = true;
  }
  std::vector<char> contact_row(std::size_t(solid.num_points()), 0);
  for (const solid::ContactNode& c : cs.nodes) contact_row[std::size_t(c.node)] = 1;
  solid::ContactSystem rim;
  for (auto& [n, r] : rows) {
    if (contact_row[std::size_t(n)]) continue;
    solid::ContactNode c;
    c.node = n;
    c.mortar_nodes = std::move(r.first);
    c.T = std::move(r.second);
    rim.nodes.push_back(std::move(c));
  }
  return rim;
}

Eigen::MatrixXd ReynoldsCoupling::solid_force(const Mesh& solid, const solid::ContactSystem& cs,
                                              const std::vector<MortarOperator>& ops) {
  const solid::ContactSystem rim = rowless_transfer(solid, cs, ops);
  const int dim = solid.dim;
  // The Reynolds pressure at the solid nodes (0 off the surface, at contact and at dropped islands).
  Eigen::VectorXd p = Eigen::VectorXd::Zero(solid.num_points());
  for (std::size_t i = 0; i < node_solid_.size(); ++i)
    for (Index n : node_solid_[i]) p[n] = solution_.pressure[Index(i)];
  AssemblyOptions opt;
  opt.components = dim;
  Eigen::VectorXd total = Eigen::VectorXd::Zero(solid.num_points() * dim);
  faces_.clear();
  for (const auto& pair : pairs_) {
    FaceForces ff;
    ff.pair = pair.name();
    // f_i = -int_{Gamma_nm} p_h phi_i n_out dA, p_h the P1/Q1 interpolant of the nodal pressures
    const Eigen::VectorXd fn = assemble_boundary_vector(
        solid, pair.nonmortar,
        [&p, dim, &ff](const ElementValues& ev, Eigen::VectorXd& Fe) {
          for (int q = 0; q < ev.num_points(); ++q) {
            double pq = 0;
            for (int a = 0; a < ev.num_nodes(); ++a) pq += ev.N(q, a) * p[ev.node(a)];
            ff.area += ev.JxW(q);
            for (int a = 0; a < ev.num_nodes(); ++a)
              for (int c = 0; c < dim; ++c) Fe[a * dim + c] -= pq * ev.normal(q)[c] * ev.N(q, a) * ev.JxW(q);
          }
        },
        opt);
    const Eigen::VectorXd fm = solid::mortar_reaction(cs, dim, fn) + solid::mortar_reaction(rim, dim, fn);
    for (Index n = 0; n < solid.num_points(); ++n)
      for (int c = 0; c < dim; ++c) ff.nonmortar[c] += fn[n * dim + c], ff.mortar[c] += fm[n * dim + c];
    total += fn + fm;
    faces_.push_back(ff);
  }
  Eigen::MatrixXd F(solid.num_points(), dim);
  for (Index n = 0; n < solid.num_points(); ++n)
    for (int c = 0; c < dim; ++c) F(n, c) = total[n * dim + c];
  return F;
}

void ReynoldsCoupling::output(h5::File& f) const {
  const std::string root = "/reynolds";
  write_reynolds_output(f, surface_, solution_, hydraulic(), root);
  for (const FaceForces& ff : faces_) {
    write_result(f, "force_nonmortar/" + ff.pair, {ff.nonmortar[0], ff.nonmortar[1], ff.nonmortar[2]}, "N", root);
    write_result(f, "force_mortar/" + ff.pair, {ff.mortar[0], ff.mortar[1], ff.mortar[2]}, "N", root);
    write_result(f, "face_area/" + ff.pair, {ff.area}, "m^2", root);
  }
}

}  // namespace fracfsi
