// Cut cells, unknowns (issue 18, docs/fluid.md "Cut cells"): nodes of Solid cells only are
// inactive; a fluid pocket enclosed by rock (cells marked Fluid inside the lower slab, away from
// every inlet and outlet) is detected by reached_from (mesh/components) and pinned, so the solve
// is not singular and the slot's flow is unchanged; hanging nodes through the cut band. The system
// carries unknowns on the active nodes only (cut_dofs.hpp), and its solution is the one on the mesh
// with the rock cells deleted (the reference: what "no unknowns inside the rock" means), also with
// a hanging node whose master lies in rock cells only.
#include <gtest/gtest.h>

#include <cstdio>

#include "cut_slot_case.hpp"

using namespace fracfsi;

namespace {

struct PocketRun {
  double q = 0, q_left = 0, q_right = 0;
  CutDofs dofs;
  std::vector<std::pair<std::string, std::string>> decisions;
  Index unknowns = 0, jacobian_rows = 0;
  Eigen::MatrixXd v;
  Eigen::VectorXd p;
};

PocketRun run(const Mesh& m, CutCells cc) {
  FluidParameters prm;
  prm.viscosity = test::kSlotMu;
  prm.density = 1;
  prm.stokes = true;
  prm.body_force = [](const Eigen::Vector3d&, double) -> Eigen::Vector3d { return {test::kSlotG, 0, 0}; };
  FluidBoundaryConditions bc;
  bc.no_slip = {"bottom"};
  CouplingParameters cp;
  cp.kind = CouplingKind::Cut;
  FluidSolver s(m, prm, bc, cp);
  CutInput in;
  in.cells = std::move(cc);
  s.set_cut(std::move(in));
  s.setup();
  EXPECT_TRUE(s.solve_steady().converged);
  PocketRun r;
  const double L = m.points.col(0).maxCoeff() - m.points.col(0).minCoeff();
  r.q = s.fluid_velocity_integral().x() / L;
  r.dofs = s.cut_dofs();
  r.decisions = s.decisions();
  r.unknowns = s.num_unknowns();
  r.jacobian_rows = s.condensed_jacobian().rows();
  r.v = s.velocity();
  r.p = s.pressure();
  r.q_left = s.boundary_flow_rate("left"), r.q_right = s.boundary_flow_rate("right");
  return r;
}

// Nodes of the non-Solid cells, plus the masters of their hanging nodes (chains: repeat): the nodes a
// mesh without the rock cells keeps.
std::vector<char> fluid_nodes(const Mesh& m, const CutCells& cc) {
  std::vector<char> keep(size_t(m.num_points()), 0);
  const CellBlock& cb = m.cell_block();
  for (Index c = 0; c < cb.size(); ++c)
    if (cc.state[size_t(c)] != CutState::Solid)
      for (Index a = 0; a < cb.conn.cols(); ++a) keep[size_t(cb.conn(c, a))] = 1;
  for (bool changed = true; changed;) {
    changed = false;
    for (const NodeConstraint& nc : m.constraints)
      if (keep[size_t(nc.node)])
        for (Index k : nc.masters)
          if (!keep[size_t(k)]) keep[size_t(k)] = 1, changed = true;
  }
  return keep;
}

// The mesh with the rock (Solid) cells deleted and the nodes they leave unused removed, its cut data
// and the old -> new node numbers (-1: removed).
struct Deleted {
  Mesh mesh;
  CutCells cells;
  std::vector<Index> node;
};

Deleted delete_rock(const Mesh& m, const CutCells& cc) {
  Deleted d;
  const std::vector<char> keep = fluid_nodes(m, cc);
  d.node.assign(keep.size(), -1);
  Index n = 0;
  for (size_t p = 0; p < keep.size(); ++p)
    if (keep[p]) d.node[p] = n++;
  d.mesh.dim = m.dim;
  d.mesh.points.resize(n, 3);
  for (size_t p = 0; p < keep.size(); ++p)
    if (keep[p]) d.mesh.points.row(d.node[p]) = m.points.row(Index(p));
  const CellBlock& cb = m.cell_block();
  std::vector<Index> cell(size_t(cb.size()), -1), rows;
  for (Index c = 0; c < cb.size(); ++c)
    if (cc.state[size_t(c)] != CutState::Solid) cell[size_t(c)] = Index(rows.size()), rows.push_back(c);
  CellBlock nb;
  nb.type = cb.type;
  nb.conn.resize(Index(rows.size()), cb.conn.cols());
  for (size_t r = 0; r < rows.size(); ++r)
    for (Index a = 0; a < cb.conn.cols(); ++a) nb.conn(Index(r), a) = d.node[size_t(cb.conn(rows[r], a))];
  d.mesh.cells.push_back(nb);
  for (const NodeConstraint& nc : m.constraints)
    if (keep[size_t(nc.node)]) {
      NodeConstraint k = nc;
      k.node = d.node[size_t(nc.node)];
      for (Index& q : k.masters) q = d.node[size_t(q)];
      d.mesh.constraints.push_back(k);
    }
  // Boundary facets whose nodes are all kept, by name.
  const CellBlock& fb = m.facets.at(0);
  CellBlock nf;
  nf.type = fb.type;
  std::vector<Index> facet(size_t(fb.size()), -1), frows;
  for (Index f = 0; f < fb.size(); ++f) {
    bool all = true;
    for (Index a = 0; a < fb.conn.cols(); ++a) all = all && keep[size_t(fb.conn(f, a))];
    if (all) facet[size_t(f)] = Index(frows.size()), frows.push_back(f);
  }
  nf.conn.resize(Index(frows.size()), fb.conn.cols());
  for (size_t r = 0; r < frows.size(); ++r)
    for (Index a = 0; a < fb.conn.cols(); ++a) nf.conn(Index(r), a) = d.node[size_t(fb.conn(frows[r], a))];
  d.mesh.facets.push_back(nf);
  for (const auto& [name, ids] : m.boundaries) {
    std::vector<Index>& kept = d.mesh.boundaries[name];  // kept even when empty (the conditions name it)
    for (Index f : ids)
      if (facet[size_t(f)] >= 0) kept.push_back(facet[size_t(f)]);
  }
  // The cut data of the kept cells.
  CutCells& o = d.cells;
  o.dim = cc.dim;
  o.region_names = cc.region_names;
  o.volume_offset = {0}, o.wall_offset = {0};
  for (Index c : rows) {
    o.state.push_back(cc.state[size_t(c)]);
    o.fluid_fraction.push_back(cc.fluid_fraction[size_t(c)]);
    o.volume.insert(o.volume.end(), cc.volume.begin() + cc.volume_offset[size_t(c)],
                    cc.volume.begin() + cc.volume_offset[size_t(c) + 1]);
    o.wall.insert(o.wall.end(), cc.wall.begin() + cc.wall_offset[size_t(c)], cc.wall.begin() + cc.wall_offset[size_t(c) + 1]);
    o.volume_offset.push_back(Index(o.volume.size()));
    o.wall_offset.push_back(Index(o.wall.size()));
  }
  for (GhostFace f : cc.ghost_faces) {
    f.cell[0] = cell[size_t(f.cell[0])], f.cell[1] = cell[size_t(f.cell[1])];
    if (f.cell[0] >= 0 && f.cell[1] >= 0) o.ghost_faces.push_back(f);
  }
  return d;
}

// Solves on m and on m with the rock deleted: the system has (d+1) x the active, reachable nodes
// unknowns, and both give the same flow (velocity, pressure, flow rates) to round-off.
PocketRun compare_with_rock_deleted(const Mesh& m, const CutCells& cc) {
  const PocketRun full = run(m, cc);
  const Deleted del = delete_rock(m, cc);
  const PocketRun ref = run(del.mesh, del.cells);
  const std::vector<char> keep = fluid_nodes(m, cc);
  Index kept = 0;
  for (char k : keep) kept += k;
  EXPECT_EQ(full.unknowns, 3 * (kept - full.dofs.num_isolated));
  EXPECT_EQ(full.jacobian_rows, full.unknowns);
  EXPECT_EQ(ref.unknowns, full.unknowns);
  EXPECT_LT(full.unknowns, 3 * m.num_points());
  double dv = 0, dp = 0;
  for (Index k = 0; k < m.num_points(); ++k)
    if (del.node[size_t(k)] >= 0) {
      dv = std::max(dv, (full.v.row(k) - ref.v.row(del.node[size_t(k)])).cwiseAbs().maxCoeff());
      dp = std::max(dp, std::abs(full.p[k] - ref.p[del.node[size_t(k)]]));
    } else {
      EXPECT_EQ(full.v.row(k).cwiseAbs().maxCoeff(), 0.0) << "velocity at the rock node " << k;
    }
  const double vmax = full.v.cwiseAbs().maxCoeff();
  std::printf("%ld nodes, %ld unknowns (%ld with the rock deleted); Q %.12f vs %.12f, Q_left %.12f vs %.12f; "
              "max |dv| / max |v| %.2e, max |dp| %.2e\n",
              long(m.num_points()), long(full.unknowns), long(ref.unknowns), full.q, ref.q, full.q_left, ref.q_left,
              dv / vmax, dp);
  EXPECT_NEAR(full.q, ref.q, 1e-10 * std::abs(ref.q));
  EXPECT_NEAR(full.q_left, ref.q_left, 1e-10 * std::abs(ref.q_left));
  EXPECT_NEAR(full.q_right, ref.q_right, 1e-10 * std::abs(ref.q_right));
  EXPECT_LT(dv, 1e-10 * vmax);
  return full;
}

}  // namespace

TEST(CutDofs, EnclosedPocketIsPinned) {
  const int n = 8;
  const double h = 1.0 / n;
  const Mesh m = test::box2(4 * h, (n + 5) * h, 4, n + 5, false, 0, -2 * h);
  const double a = 0.37 * h;
  CutCells cc = test::half_space_cut_cells(m, test::slot_walls(a, a + 1));
  const PocketRun plain = run(m, cc);
  // Pocket: the two middle cells of the lowest row (y in [-2h, -h]) become fluid; the row above is
  // rock, the bottom side is a wall: no inlet or outlet reaches them.
  for (Index c : {Index(1), Index(2)}) cc.state[size_t(c)] = CutState::Fluid, cc.fluid_fraction[size_t(c)] = 1;
  const PocketRun pocket = run(m, cc);
  std::printf("active nodes %ld of %ld, isolated %ld in %ld region(s); Q %.10f vs %.10f without the pocket\n",
              long(pocket.dofs.num_active), long(m.num_points()), long(pocket.dofs.num_isolated),
              long(pocket.dofs.isolated_regions), pocket.q, plain.q);
  EXPECT_EQ(plain.dofs.num_isolated, 0);
  EXPECT_EQ(pocket.dofs.num_isolated, 6);
  EXPECT_EQ(pocket.dofs.isolated_regions, 1);
  EXPECT_EQ(pocket.dofs.num_active, plain.dofs.num_active + 6);
  EXPECT_NEAR(pocket.q, plain.q, 1e-12);
  bool said = false;
  for (const auto& [what, choice] : pocket.decisions) said = said || what == "cut-off fluid";
  EXPECT_TRUE(said);
  // Inactive: every node of the two rows of rock cells below and the three above except the ones the
  // cut cells share.
  EXPECT_EQ(plain.dofs.num_active, 5 * (n + 2));
}

TEST(CutDofs, HangingNodesThroughTheCutBand) {
  // The cells of the lower half of the slot (with the lower wall's cut cells) refined once: hanging
  // nodes at y = 0.5 inside the fluid and at y = 0 under the cut cells.
  const int n = 8;
  const double h = 1.0 / n;
  const Mesh coarse = test::box2(4 * h, (n + 5) * h, 4, n + 5, false, 0, -2 * h);
  const Mesh m = test::refine_box(coarse, [&](const Eigen::Vector3d& x) { return x.y() > 0 && x.y() < 0.5; });
  const double a = 0.37 * h;
  const PocketRun r = run(m, test::half_space_cut_cells(m, test::slot_walls(a, a + 1)));
  const double qe = test::slot_exact_q(1, 0), err = (r.q - qe) / qe;
  std::printf("refined lower half, %zu hanging nodes: flow-rate error %+.4f %%\n", m.constraints.size(), 100 * err);
  EXPECT_FALSE(m.constraints.empty());
  EXPECT_LT(std::abs(err), 0.025);
}

TEST(CutDofs, UnknownsOnlyOnActiveNodesSameFlowAsWithTheRockDeleted) {
  const int n = 8;
  const double h = 1.0 / n;
  const Mesh m = test::box2(4 * h, (n + 5) * h, 4, n + 5, false, 0, -2 * h);
  const double a = 0.37 * h;
  const PocketRun r = compare_with_rock_deleted(m, test::half_space_cut_cells(m, test::slot_walls(a, a + 1)));
  // The slot's flow rate against the cubic law (the acceptance bound at 8 cells across).
  const double qe = test::slot_exact_q(1, 0);
  EXPECT_LT(std::abs(r.q - qe) / qe, 0.025);
}

TEST(CutDofs, HangingNodeWithAMasterInsideTheRock) {
  // The slot with the cells of the lower cut row and the row above refined: hanging nodes on y = 0
  // over the Solid coarse row. Two fine cells of the cut row (x in [h/2, 3h/2]) are made rock by
  // hand (a notch; its sides carry no wall points: traction-free), so that the coarse vertex B = (h, 0)
  // lies in rock cells only while the hanging nodes (h/2, 0) and (3h/2, 0), masters B and a fluid
  // corner, stay in fluid cells: B must keep unknowns (the hanging nodes' interpolation), and the
  // flow is the one with the rock deleted.
  const int n = 8;
  const double h = 1.0 / n;
  const Mesh coarse = test::box2(4 * h, (n + 5) * h, 4, n + 5, false, 0, -2 * h);
  const Mesh m = test::refine_box(coarse, [&](const Eigen::Vector3d& x) { return x.y() > 0 && x.y() < 2 * h; });
  const double a = 0.37 * h;
  CutCells cc = test::half_space_cut_cells(m, test::slot_walls(a, a + 1));
  const CellBlock& cb = m.cell_block();
  std::vector<char> notch(size_t(cb.size()), 0);
  for (Index c = 0; c < cb.size(); ++c) {
    const Eigen::Vector3d ctr = vertex_centroid(cell_coordinates(m, cb, c));
    if (ctr.y() > 0 && ctr.y() < 0.5 * h && ctr.x() > 0.5 * h && ctr.x() < 1.5 * h) notch[size_t(c)] = 1;
  }
  std::vector<WallPoint> wall;
  std::vector<Index> wo = {0};
  for (Index c = 0; c < cb.size(); ++c) {
    if (!notch[size_t(c)]) wall.insert(wall.end(), cc.wall.begin() + cc.wall_offset[size_t(c)], cc.wall.begin() + cc.wall_offset[size_t(c) + 1]);
    else cc.state[size_t(c)] = CutState::Solid, cc.fluid_fraction[size_t(c)] = 0;
    wo.push_back(Index(wall.size()));
  }
  cc.wall = wall, cc.wall_offset = wo;
  std::vector<GhostFace> faces;
  for (const GhostFace& f : cc.ghost_faces)
    if (!notch[size_t(f.cell[0])] && !notch[size_t(f.cell[1])]) faces.push_back(f);
  cc.ghost_faces = faces;
  Index B = -1, masters_in_rock = 0;
  for (Index p = 0; p < m.num_points(); ++p)
    if ((m.points.row(p) - Eigen::RowVector3d(h, 0, 0)).norm() < 1e-12) B = p;
  ASSERT_GE(B, 0);
  const std::vector<char> in_fluid_cells = [&] {
    std::vector<char> f(size_t(m.num_points()), 0);
    for (Index c = 0; c < cb.size(); ++c)
      if (cc.state[size_t(c)] != CutState::Solid)
        for (Index k = 0; k < cb.conn.cols(); ++k) f[size_t(cb.conn(c, k))] = 1;
    return f;
  }();
  for (const NodeConstraint& nc : m.constraints)
    if (in_fluid_cells[size_t(nc.node)])
      for (Index k : nc.masters) masters_in_rock += !in_fluid_cells[size_t(k)];
  EXPECT_FALSE(in_fluid_cells[size_t(B)]);
  EXPECT_EQ(masters_in_rock, 2);  // B, for the two hanging nodes beside it
  const PocketRun r = compare_with_rock_deleted(m, cc);
  EXPECT_GE(r.dofs.index[size_t(B)], 0);
  EXPECT_NE(r.v(B, 0), 0.0);
}
