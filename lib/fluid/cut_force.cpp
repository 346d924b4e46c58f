#include "fluid/cut_force.hpp"

#include "base/error.hpp"
#include "fe/element_values.hpp"
#include "fluid/cut_quadrature.hpp"

namespace fracfsi {

void for_each_cut_wall_cell(const Mesh& fluid, const CutCells& cc,
                            const std::function<void(const CellBlock&, Index, const ElementValues&, Index, Index)>& f) {
  for (Index cell = 0; cell < fluid.num_cells(); ++cell) {
    const Index w0 = cc.wall_offset[size_t(cell)], w1 = cc.wall_offset[size_t(cell) + 1];
    if (w1 == w0 || cc.state[size_t(cell)] == CutState::Solid) continue;
    const auto [blk, row] = fluid.locate_cell(cell);
    const CellBlock& b = fluid.cells[size_t(blk)];
    ElementValues ev(fluid, b, cut_rule(fluid, b, row, cc.wall, w0, w1));
    ev.reinit(row);
    f(b, row, ev, w0, w1);
  }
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
  for_each_cut_wall_cell(fluid, cc, [&](const CellBlock& b, Index row, const ElementValues& ev, Index w0, Index w1) {
    NsElementState st;
    const int nn = int(b.conn.cols());
    st.v.resize(nn, d);
    st.p.resize(nn);
    for (int a = 0; a < nn; ++a) {
      st.v.row(a) = v.row(b.conn(row, a)).head(d);
      st.p[a] = p[b.conn(row, a)];
    }
    const Eigen::MatrixXd t = nitsche_traction(ev, &cc.wall[size_t(w0)], g.middleRows(w0, w1 - w0), s, st);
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
