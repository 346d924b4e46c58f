#include "reynolds/reynolds_solver.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "base/error.hpp"
#include "mesh/components.hpp"

namespace fracfsi {

double mean_cubed_aperture(double a0, double a1, double a2) {
  // (1/|T|) int_T (sum a_i phi_i)^3 = (sum_{i<=j<=k} a_i a_j a_k) / 10
  return (a0 * a0 * a0 + a1 * a1 * a1 + a2 * a2 * a2 + a0 * a0 * (a1 + a2) + a1 * a1 * (a0 + a2) +
          a2 * a2 * (a0 + a1) + a0 * a1 * a2) /
         10;
}

namespace {

// Gradients of the three P1 basis functions of a triangle in space (in its plane) and its area:
// grad phi_i = n x e_i / (2 A), e_i the edge opposite node i, counter-clockwise about n.
struct TriangleGeometry {
  Eigen::Vector3d grad[3];
  double area = 0;
};

TriangleGeometry triangle_geometry(const Points& x, Index n0, Index n1, Index n2) {
  const Eigen::Vector3d p0 = x.row(n0).transpose(), p1 = x.row(n1).transpose(), p2 = x.row(n2).transpose();
  const Eigen::Vector3d c = (p1 - p0).cross(p2 - p0);
  TriangleGeometry g;
  g.area = 0.5 * c.norm();
  if (!(g.area > 0)) return g;
  const Eigen::Vector3d n = c.normalized();
  const Eigen::Vector3d e[3] = {p2 - p1, p0 - p2, p1 - p0};
  for (int i = 0; i < 3; ++i) g.grad[i] = n.cross(e[i]) / (2 * g.area);
  return g;
}

}  // namespace

ReynoldsSolution solve_reynolds(const FractureSurface& s, const ReynoldsParameters& prm,
                                const ReynoldsBoundaryConditions& bc, const std::string& source) {
  const Mesh& m = s.mesh;
  const CellBlock& tris = m.cell_block();
  const Index nn = m.num_points(), nt = tris.size();
  if (s.aperture.size() != nn) throw InputError(source + ": aperture field size differs from the node count");
  if (!(prm.viscosity > 0)) throw InputError("viscosity must be > 0");
  if (bc.pressure.empty()) throw InputError(source + ": no pressure boundary (the pressure would be undetermined)");
  ReynoldsSolution sol;

  // 1. Contact: nodes with a <= a_min; a triangle with a contact node is impermeable.
  std::vector<char> contact(size_t(nn), 0);
  for (Index i = 0; i < nn; ++i) {
    if (!std::isfinite(s.aperture[i]) || s.aperture[i] < 0)
      throw InputError(source + ": aperture must be finite and >= 0 (node " + std::to_string(i) + ")");
    if (s.aperture[i] <= prm.contact_aperture) contact[size_t(i)] = 1, ++sol.contact_nodes;
  }
  sol.contact_fraction = double(sol.contact_nodes) / double(nn);
  sol.open.assign(size_t(nt), 0);
  std::vector<Index> open_cells;
  if (s.corner_aperture.size() && (s.corner_aperture.rows() != nt || s.corner_aperture.cols() != 3))
    throw InputError(source + ": corner apertures must be n_triangles x 3");
  for (Index t = 0; t < nt; ++t) {
    bool o = true;
    for (int k = 0; k < 3; ++k)
      o = o && !contact[size_t(tris.conn(t, k))] && s.corner(t, k) > prm.contact_aperture;
    if (o) sol.open[size_t(t)] = 1, open_cells.push_back(t);
  }

  // 2. Pressure boundary nodes (the first name wins at shared nodes), then the open nodes reached
  //    from them; every other open component is an island and leaves the system.
  std::vector<char> fixed(size_t(nn), 0);
  Eigen::VectorXd p = Eigen::VectorXd::Zero(nn);
  std::vector<Index> seeds;
  std::map<Index, std::string> owner;  // pressure node -> its boundary
  for (const auto& [name, value] : bc.pressure)
    for (Index i : boundary_nodes(m, name, source))
      if (!fixed[size_t(i)]) fixed[size_t(i)] = 1, p[i] = value, seeds.push_back(i), owner[i] = name;
  for (const auto& name : bc.no_flow) boundary_nodes(m, name, source);  // names checked
  std::vector<char> in_open(size_t(nn), 0);
  for (Index t : open_cells)
    for (int k = 0; k < 3; ++k) in_open[size_t(tris.conn(t, k))] = 1;
  if (open_cells.empty()) throw SolverError(source + ": every triangle touches contact: no open fracture");
  const Graph g = node_graph(m, open_cells);
  sol.active = reached_from(g, seeds, in_open);
  const Components comp = connected_components(g, in_open);
  std::vector<char> component_reached(size_t(comp.count), 0);
  for (Index i = 0; i < nn; ++i)
    if (sol.active[size_t(i)]) component_reached[size_t(comp.label[size_t(i)])] = 1;
  for (Index c = 0; c < comp.count; ++c)
    if (!component_reached[size_t(c)]) ++sol.islands, sol.island_nodes += comp.sizes[size_t(c)];
  for (Index i = 0; i < nn; ++i)
    if (!in_open[size_t(i)] && !contact[size_t(i)]) ++sol.island_nodes;  // open node with only closed triangles

  // 3. Numbering of the free unknowns: active nodes without a pressure value.
  std::vector<Index> dof(size_t(nn), -1);
  for (Index i = 0; i < nn; ++i)
    if (sol.active[size_t(i)] && !fixed[size_t(i)]) dof[size_t(i)] = sol.unknowns++;

  // 4. Assembly: K_ij = T_e A grad phi_i . grad phi_j over the open triangles of active nodes;
  //    the fixed columns go to the right-hand side.
  sol.transmissivity = Eigen::VectorXd::Zero(nt);
  std::vector<Eigen::Triplet<double, int>> trip;
  trip.reserve(size_t(9 * open_cells.size()));
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(sol.unknowns);
  std::vector<TriangleGeometry> geo(static_cast<size_t>(nt));
  for (Index t : open_cells) {
    const Index n[3] = {tris.conn(t, 0), tris.conn(t, 1), tris.conn(t, 2)};
    const TriangleGeometry tg = triangle_geometry(m.points, n[0], n[1], n[2]);
    if (!(tg.area > 0)) throw InputError(source + ": degenerate triangle " + std::to_string(t));
    geo[size_t(t)] = tg;
    const double T = mean_cubed_aperture(s.corner(t, 0), s.corner(t, 1), s.corner(t, 2)) / (12 * prm.viscosity);
    sol.transmissivity[t] = T;
    if (!sol.active[size_t(n[0])]) continue;  // an island triangle (all its nodes share the component)
    for (int i = 0; i < 3; ++i) {
      const Index di = dof[size_t(n[i])];
      if (di < 0) continue;
      for (int j = 0; j < 3; ++j) {
        const double k = T * tg.area * tg.grad[i].dot(tg.grad[j]);
        const Index dj = dof[size_t(n[j])];
        if (dj >= 0) trip.emplace_back(int(di), int(dj), k);
        else rhs[di] -= k * p[n[j]];
      }
    }
  }

  // 5. The SPD solve.
  if (sol.unknowns > 0) {
    SparseMatrix K(int(sol.unknowns), int(sol.unknowns));
    K.setFromTriplets(trip.begin(), trip.end());
    auto solver = make_solver(prm.linear_solver);
    solver->factorize(K);
    const Eigen::VectorXd x = solver->solve(rhs);
    sol.solve = solver->info();
    for (Index i = 0; i < nn; ++i)
      if (dof[size_t(i)] >= 0) p[i] = x[dof[size_t(i)]];
  }
  for (Index i = 0; i < nn; ++i)
    if (!sol.active[size_t(i)]) p[i] = 0;
  sol.pressure = p;

  // 6. Flux per triangle and the flow through each boundary: at a pressure node the reaction
  //    (K p)_i = -(outward flow through its part of the boundary), the conservative boundary flux.
  sol.flux.setZero(nt, 3);
  std::map<Index, double> reaction;
  for (Index t : open_cells) {
    const Index n[3] = {tris.conn(t, 0), tris.conn(t, 1), tris.conn(t, 2)};
    if (!sol.active[size_t(n[0])]) continue;
    const TriangleGeometry& tg = geo[size_t(t)];
    const double T = sol.transmissivity[t];
    Eigen::Vector3d gp = Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i) gp += p[n[i]] * tg.grad[i];
    sol.flux.row(t) = (-T * gp).transpose();
    for (int i = 0; i < 3; ++i)
      if (fixed[size_t(n[i])]) reaction[n[i]] += T * tg.area * tg.grad[i].dot(gp);
  }
  for (const auto& [name, value] : bc.pressure) sol.flow_rate[name] = 0;
  for (const auto& name : bc.no_flow) sol.flow_rate.emplace(name, 0.0);
  for (const auto& [node, r] : reaction) sol.flow_rate[owner[node]] -= r;
  // Conservation relative to the flow scale T_max dp (the flow through a square of the largest
  // transmissivity), which stays meaningful when contact blocks the flow (Q -> 0).
  double sum = 0, pmin = 0, pmax = 0, tmax = 0;
  bool first = true;
  for (const auto& [name, value] : bc.pressure) {
    sum += sol.flow_rate[name];
    pmin = first ? value : std::min(pmin, value), pmax = first ? value : std::max(pmax, value), first = false;
  }
  for (Index t : open_cells) tmax = std::max(tmax, sol.transmissivity[t]);
  const double scale = tmax * (pmax - pmin);
  sol.imbalance = scale > 0 ? std::abs(sum) / scale : 0;
  return sol;
}

}  // namespace fracfsi
