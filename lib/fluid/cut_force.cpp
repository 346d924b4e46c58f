#include "fluid/cut_force.hpp"

#include <algorithm>
#include <vector>

#include "base/error.hpp"
#include "fe/geometry.hpp"
#include "fe/lagrange.hpp"
#include "fe/element_values.hpp"
#include "fluid/cut_quadrature.hpp"

namespace fracfsi {

namespace {

// Extrapolation distance of points (reference coordinates xi) outside the reference cell [0,1]^d.
double outside(const Eigen::Vector3d& xi, int d) {
  double o = 0;
  for (int k = 0; k < d; ++k) o = std::max({o, -xi[k], xi[k] - 1});
  return o;
}

}  // namespace

void for_each_cut_wall_cell(const Mesh& fluid, const CutCells& cc, const std::function<void(const WallCell&)>& f) {
  std::vector<std::vector<Index>> partners;  // cell -> its ghost-face neighbours, at the first small cut
  const int d = fluid.dim;
  for (Index cell = 0; cell < fluid.num_cells(); ++cell) {
    const Index w0 = cc.wall_offset[size_t(cell)], w1 = cc.wall_offset[size_t(cell) + 1];
    if (w1 == w0 || cc.state[size_t(cell)] == CutState::Solid) continue;
    const auto [blk, row] = fluid.locate_cell(cell);
    const CellBlock& b = fluid.cells[size_t(blk)];
    ElementValues ev(fluid, b, cut_rule(fluid, b, row, cc.wall, w0, w1));
    ev.reinit(row);
    WallCell wc;
    wc.block = wc.flux_block = &b, wc.row = wc.flux_row = row, wc.ev = wc.flux_ev = &ev, wc.w0 = w0, wc.w1 = w1;
    if (cc.fluid_fraction[size_t(cell)] >= kWallRootFraction) {
      f(wc);
      continue;
    }
    if (partners.empty()) {
      partners.resize(size_t(fluid.num_cells()));
      for (const GhostFace& g : cc.ghost_faces)
        partners[size_t(g.cell[0])].push_back(g.cell[1]), partners[size_t(g.cell[1])].push_back(g.cell[0]);
    }
    Index root = -1;
    double best = 1 + 1e-9, best_fraction = 0;
    std::vector<CutPoint> pts, best_pts;
    for (Index c : partners[size_t(cell)]) {
      if (cc.state[size_t(c)] == CutState::Solid || cc.fluid_fraction[size_t(c)] < kWallRootFraction) continue;
      const auto [cb, cr] = fluid.locate_cell(c);
      const CellBlock& B = fluid.cells[size_t(cb)];
      if (B.type != b.type) continue;
      const NodeCoords X = cell_coordinates(fluid, B, cr);
      pts.assign(cc.wall.begin() + w0, cc.wall.begin() + w1);
      double o = 0;  // how far the points lie outside B's reference cell
      for (CutPoint& p : pts) {
        const ReferencePoint r = map_to_reference(B.type, X, p.x);
        p.ref = r.xi;
        for (int k = 0; k < d; ++k) o = std::max({o, -r.xi[k], r.xi[k] - 1});
        if (!r.converged) o = 2;
      }
      const double fr = cc.fluid_fraction[size_t(c)];
      if (o < best - 1e-9 || (o < best + 1e-9 && fr > best_fraction)) root = c, best = o, best_fraction = fr, best_pts = pts;
    }
    if (root < 0) {  // no well-cut neighbour (a gap thinner than the threshold): the cell's own flux
      f(wc);
      continue;
    }
    const auto [rb, rr] = fluid.locate_cell(root);
    const CellBlock& B = fluid.cells[size_t(rb)];
    ElementValues rev(fluid, B, cut_rule(fluid, B, rr, best_pts.data(), Index(best_pts.size())));
    rev.reinit(rr);
    wc.flux_block = &B, wc.flux_row = rr, wc.flux_ev = &rev;
    f(wc);
  }
}

Eigen::MatrixXd wall_cell_traction(const WallCell& wc, const CutCells& cc, const Eigen::MatrixXd& g,
                                   const NitscheSettings& s, const NsElementState& st, const NsElementState* flux_st) {
  return nitsche_traction(*wc.ev, wc.split() ? wc.flux_ev : nullptr, &cc.wall[size_t(wc.w0)],
                          g.middleRows(wc.w0, wc.w1 - wc.w0), s, st, wc.split() ? flux_st : nullptr);
}

NitscheSettings cut_force_settings(const FluidParameters& prm, const CouplingParameters& cp, double dt) {
  NitscheSettings s;
  s.rho = prm.density, s.mu = prm.viscosity, s.stokes = prm.stokes, s.picard = false, s.dt = dt;
  s.gamma = cp.nitsche_penalty;
  return s;
}

Eigen::MatrixXd cut_wall_velocity(const CutCells& cc, const Mesh& solid, const Eigen::MatrixXd& us) {
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(Index(cc.wall.size()), 3);
  if (us.size() == 0) return g;
  if (us.rows() != solid.num_points() || us.cols() < solid.dim) throw InputError("solid velocity has the wrong shape");
  for (size_t q = 0; q < cc.wall.size(); ++q) {
    const WallPoint& wp = cc.wall[q];
    if (wp.solid_cell < 0) continue;
    const auto [blk, row] = solid.locate_cell(wp.solid_cell);
    const Connectivity& conn = solid.cells[size_t(blk)].conn;
    for (Index a = 0; a < conn.cols(); ++a) g.row(Index(q)).head(solid.dim) += wp.bary[a] * us.row(conn(row, a));
  }
  return g;
}

CutForce cut_solid_force(const Mesh& fluid, const CutCells& cc, const Eigen::MatrixXd& v, const Eigen::VectorXd& p,
                         const Mesh& solid, const Eigen::MatrixXd& solid_velocity, const NitscheSettings& s) {
  const int d = fluid.dim;
  const Eigen::MatrixXd g = cut_wall_velocity(cc, solid, solid_velocity);
  CutForce out;
  out.nodal = Eigen::MatrixXd::Zero(solid.num_points(), d);
  for (const std::string& name : cc.region_names) out.regions[name].setZero();
  auto state = [&](const CellBlock& b, Index row) {
    NsElementState st;
    const int nn = int(b.conn.cols());
    st.v.resize(nn, d);
    st.p.resize(nn);
    for (int a = 0; a < nn; ++a) {
      st.v.row(a) = v.row(b.conn(row, a)).head(d);
      st.p[a] = p[b.conn(row, a)];
    }
    return st;
  };
  for_each_cut_wall_cell(fluid, cc, [&](const WallCell& wc) {
    const Index w0 = wc.w0, w1 = wc.w1;
    const NsElementState st = state(*wc.block, wc.row);
    const NsElementState fst = wc.split() ? state(*wc.flux_block, wc.flux_row) : NsElementState{};
    const Eigen::MatrixXd t = wall_cell_traction(wc, cc, g, s, st, &fst);
    for (Index q = 0; q < w1 - w0; ++q) {
      const WallPoint& wp = cc.wall[size_t(w0 + q)];
      const Eigen::Vector3d f = wp.w * t.row(q).transpose();
      const std::string name = wp.region >= 0 && size_t(wp.region) < cc.region_names.size()
                                   ? cc.region_names[size_t(wp.region)]
                                   : std::string("solid");
      out.regions.try_emplace(name, Eigen::Vector3d::Zero()).first->second += f;
      if (wp.solid_cell < 0) {
        out.unassigned += f;
        continue;
      }
      const auto [sb, sr] = solid.locate_cell(wp.solid_cell);
      const Connectivity& conn = solid.cells[size_t(sb)].conn;
      for (Index a = 0; a < conn.cols(); ++a) out.nodal.row(conn(sr, a)) += wp.bary[a] * f.head(d).transpose();
    }
  });
  return out;
}

}  // namespace fracfsi
