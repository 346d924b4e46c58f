// The slot of the cut-cell tests (issue 18): two rock walls (half-spaces, cut_fixture.hpp) a gap
// apart, between the grid lines of a uniform quad box, the flow driven by a body force G along the
// slot, do-nothing ends. Without wall velocity the exact solution is plane Poiseuille flow,
// u = G/(2 mu) s (gap - s), p = 0, flow rate Q = G gap^3 / (12 mu) per unit width (the cubic law).
// With a cross flow V through both walls (injection at the lower, suction at the upper wall:
// v = V everywhere) it is the asymptotic suction profile, U'' - (V/nu) U' = -G/mu, exact too:
//   U = G/(mu k) [s - gap (e^{k s} - 1)/(e^{k gap} - 1)],  k = V/nu,
//   Q = G/(mu k) [gap^2/2 - gap/k + gap^2/(e^{k gap} - 1)].
// The flow rate is measured as int_F v . t over (the middle half of) the slot divided by its length.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "cut_condition.hpp"
#include "cut_fixture.hpp"
#include "fluid/cut_quadrature.hpp"
#include "fluid_test_util.hpp"

namespace fracfsi::test {

constexpr double kSlotGap = 1.0, kSlotMu = 1.0, kSlotG = 1.0;

struct SlotCase {
  int across = 8;        // cells across the gap
  double offset = 0.3;   // lower wall at offset * h above a grid line
  double angle = 0;      // tilt (radians); the middle half of the slot is measured
  double rho = 1;
  bool stokes = true;
  double cross_velocity = 0;  // V through the walls (angle 0 only)
  int length = 4;             // cells along x (and z in 3D)
  int depth = 0;              // 3D: cells along z (0: length)
  int dim = 2;
  // Cut cells from compute_cut_cells (transfer/cut_cells.hpp) against triangle / tetrahedron slab
  // meshes instead of the exact fixture; straight slabs end flush with the fluid box (their end faces
  // on its boundary), tilted ones overhang it.
  bool geometry = false;
  // Driven by the pressure drop G L between left and right (traction on the fluid part of the
  // facets, cut_boundary.hpp) instead of the body force (angle 0 only).
  bool pressure_driven = false;
  std::string linear_solver = "auto";
  CouplingParameters cp = [] {
    CouplingParameters c;
    c.kind = CouplingKind::Cut;
    return c;
  }();
};

struct SlotResult {
  double q = 0, q_exact = 0, err = 0;  // flow rate, exact, relative error
  Eigen::Vector3d force_lower, force_upper;
  double force_expected = 0;           // G * gap * L / 2 per wall (Poiseuille), along the slot
  NonlinearReport rep;
  Index cut_cells = 0, active_nodes = 0, nodes = 0;
  Index unknowns = 0;                  // size of the linear system (compact: (d+1) x nodes with unknowns)
  double min_fraction = 1;
  double cond = 0;                     // 2-norm condition number of the free block (if asked)
  double q_left = 0, q_right = 0;      // outward flow rates through the fluid part of the ends
};

// Largest difference of neighbouring entries (cyclic: the last offset's neighbour is the next grid
// line's first) and the largest |entry|: "smooth in the offset" is jump < 0.1 max.
inline std::pair<double, double> offset_jump(const std::vector<double>& e) {
  double jump = 0, emax = 0;
  for (size_t k = 0; k < e.size(); ++k)
    jump = std::max(jump, std::abs(e[(k + 1) % e.size()] - e[k])), emax = std::max(emax, std::abs(e[k]));
  return {jump, emax};
}

inline double slot_exact_q(double rho, double V) {
  const double g = kSlotGap;
  if (V == 0) return kSlotG * g * g * g / (12 * kSlotMu);
  const double k = V * rho / kSlotMu;
  return kSlotG / (kSlotMu * k) * (g * g / 2 - g / k + g * g / std::expm1(k * g));
}

// The two rock slabs as one simplex mesh with regions "lower" and "upper": boxes below y = a and
// above y = b (b - a = gap / cos angle), x in [x0, x1] (z in [0, W] in 3D), rotated by `angle` about
// (x_mid, a) and (x_mid, b).
inline Mesh slot_slabs(int dim, double a, double b, double angle, double x0, double x1, double x_mid, double thick,
                       double W) {
  std::vector<Mesh> parts;
  for (int k = 0; k < 2; ++k) {
    BoxSpec bs;
    bs.dim = dim;
    bs.simplex = true;
    bs.lo = {x0, k ? b : a - thick, 0};
    bs.hi = {x1, k ? b + thick : a, dim == 3 ? W : 1};
    bs.n = {5, 2, dim == 3 ? 3 : 1};
    Mesh s = make_box(bs);
    const double yc = k ? b : a, c = std::cos(angle), sn = std::sin(angle);
    for (Index p = 0; p < s.num_points(); ++p) {
      const double dx = s.points(p, 0) - x_mid, dy = s.points(p, 1) - yc;
      s.points(p, 0) = x_mid + c * dx - sn * dy;
      s.points(p, 1) = yc + sn * dx + c * dy;
    }
    parts.push_back(std::move(s));
  }
  return merge(parts, {"lower", "upper"});
}

inline SlotResult solve_slot(const SlotCase& sc, bool condition = false) {
  const double h = kSlotGap / sc.across;
  const double tilt_rise = std::abs(std::tan(sc.angle)) * sc.length * h;
  const int below = 2 + int(std::ceil(tilt_rise / h)), above = 3 + int(std::ceil(tilt_rise / h));
  const int ny = sc.across + below + above;
  const double L = sc.length * h;
  const int nz = sc.depth > 0 ? sc.depth : sc.length;
  const double W = nz * h;  // 3D: the extent along z
  const Mesh m = sc.dim == 2 ? box2(L, ny * h, sc.length, ny, false, 0, -below * h)
                             : box3({0, -below * h, 0}, {L, (ny - below) * h, W}, {sc.length, ny, nz});
  const double a = sc.offset * h, x_mid = 0.5 * L, b = a + kSlotGap / std::cos(sc.angle);
  CutInput in;
  Mesh slabs;
  if (sc.geometry) {
    const double over = sc.angle == 0 ? 0.0 : L;
    slabs = slot_slabs(sc.dim, a, b, sc.angle, -over, L + over, x_mid, (ny + 2) * h, W);
    in.cells = compute_cut_cells(m, slabs);
  } else {
    in.cells = half_space_cut_cells(m, slot_walls(a, b, sc.angle, x_mid));
  }
  Mesh solid;  // one triangle carrying the wall velocity (0, V)
  if (sc.cross_velocity != 0) {
    solid.dim = 2;
    solid.points = Points::Zero(3, 3);
    solid.points(1, 0) = solid.points(2, 1) = 1;
    CellBlock tri;
    tri.type = CellType::Triangle;
    tri.conn.resize(1, 3);
    tri.conn << 0, 1, 2;
    solid.cells.push_back(tri);
    for (WallPoint& w : in.cells.wall) w.solid_cell = 0, w.bary = Eigen::Vector4d(1, 0, 0, 0);
    in.solid = &solid;
    in.solid_velocity = Eigen::MatrixXd::Zero(3, 2);
    in.solid_velocity.col(1).setConstant(sc.cross_velocity);
  }
  const Eigen::Vector3d t(std::cos(sc.angle), std::sin(sc.angle), 0);
  FluidParameters prm;
  prm.density = sc.rho;
  prm.viscosity = kSlotMu;
  prm.stokes = sc.stokes;
  prm.linear_solver = sc.linear_solver;
  FluidBoundaryConditions bc;  // every side do-nothing
  if (sc.pressure_driven && sc.dim == 3) bc.free_slip = {"front", "back"};
  if (sc.pressure_driven) bc.pressure = {{"left", kSlotG * L}, {"right", 0.0}};
  else prm.body_force = [t](const Eigen::Vector3d&, double) -> Eigen::Vector3d { return kSlotG * t; };
  FluidSolver s(m, prm, bc, sc.cp);
  SlotResult r;
  for (size_t k = 0; k < in.cells.state.size(); ++k)
    if (in.cells.state[k] == CutState::Cut) ++r.cut_cells, r.min_fraction = std::min(r.min_fraction, in.cells.fluid_fraction[k]);
  s.set_cut(std::move(in));
  s.setup();
  r.rep = s.solve_steady();
  EXPECT_TRUE(r.rep.converged);
  r.nodes = m.num_points();
  r.active_nodes = s.cut_dofs().num_active;
  r.unknowns = s.num_unknowns();
  std::vector<char> mask(size_t(m.num_cells()), 0);
  const CellBlock& cb = m.cell_block();
  double x0 = 1e300, x1 = -1e300;
  for (Index c = 0; c < cb.size(); ++c) {
    const Eigen::Vector3d ctr = vertex_centroid(cell_coordinates(m, cb, c));
    if (sc.angle == 0 || (ctr.x() > 0.25 * L && ctr.x() < 0.75 * L)) {
      mask[size_t(c)] = 1;
      x0 = std::min(x0, ctr.x() - 0.5 * h), x1 = std::max(x1, ctr.x() + 0.5 * h);
    }
  }
  const Eigen::Vector3d I = fluid_velocity_integral(m, *s.cut_cells(), s.velocity(), 3, mask);
  r.q = I.dot(t) / ((x1 - x0) / std::cos(sc.angle)) / (sc.dim == 3 ? W : 1.0);
  r.q_exact = slot_exact_q(sc.rho, sc.cross_velocity);
  r.err = (r.q - r.q_exact) / r.q_exact;
  r.q_left = s.boundary_flow_rate("left"), r.q_right = s.boundary_flow_rate("right");
  const auto F = s.solid_region_forces();
  r.force_lower = F.at("lower"), r.force_upper = F.at("upper");
  r.force_expected = kSlotG * kSlotGap * L / std::cos(sc.angle) / 2 * (sc.dim == 3 ? W : 1.0);
  if (condition) r.cond = free_block_condition(s.condensed_jacobian());
  return r;
}

// The acceptance sweep: 20 offsets s = k / 20 of `base` at 8 and 16 cells across, printed as a table
// and checked against 2.5 % / 0.7 % and for smoothness.
inline void offset_sweep(SlotCase base) {
  std::printf("  offset   8 across    16 across\n");
  std::vector<double> e8, e16;
  for (int k = 0; k < 20; ++k) {
    base.offset = k / 20.0;
    base.across = 8;
    const SlotResult r8 = solve_slot(base);
    base.across = 16;
    const SlotResult r16 = solve_slot(base);
    std::printf("  %5.2f   %+.4f %%   %+.4f %%\n", base.offset, 100 * r8.err, 100 * r16.err);
    e8.push_back(r8.err), e16.push_back(r16.err);
    EXPECT_LT(std::abs(r8.err), 0.025) << "8 across, offset " << base.offset;
    EXPECT_LT(std::abs(r16.err), 0.007) << "16 across, offset " << base.offset;
  }
  // The observed order from 8 to 16 across at every offset (acceptance: >= 1.5).
  double order_min = 1e300;
  for (size_t k = 0; k < e8.size(); ++k) order_min = std::min(order_min, std::log2(std::abs(e8[k] / e16[k])));
  std::printf("  observed order 8 -> 16 across: at least %.3f over the offsets\n", order_min);
  EXPECT_GE(order_min, 1.5);
  // Smooth in the offset: neighbouring offsets (and the wrap-around to the next grid line) differ
  // by less than a tenth of the error itself (the volume coupling jumps by tens of per cent).
  for (const auto* e : {&e8, &e16}) {
    const auto [jump, emax] = offset_jump(*e);
    std::printf("  largest jump between neighbouring offsets: %.4f %% (largest error %.4f %%)\n", 100 * jump, 100 * emax);
    EXPECT_LT(jump, 0.1 * emax);
  }
}

}  // namespace fracfsi::test
