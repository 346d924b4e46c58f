#include "mesh/box.hpp"

#include <stdexcept>

#include "mesh/orientation.hpp"

namespace fracfsi {

namespace {

// Kuhn subdivision: every simplex contains the box's lowest and highest corner, so the face
// diagonals run lowest -> highest corner on every face and neighbouring cells conform.
const int kKuhnTets[6][4] = {{0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6},
                             {0, 7, 4, 6}, {0, 4, 5, 6}, {0, 5, 1, 6}};

}  // namespace

Mesh make_box(const BoxSpec& s) {
  if (s.dim != 2 && s.dim != 3) throw std::invalid_argument("make_box: dim must be 2 or 3");
  const int nx = s.n[0], ny = s.n[1], nz = s.dim == 3 ? s.n[2] : 0;
  if (nx < 1 || ny < 1 || (s.dim == 3 && nz < 1))
    throw std::invalid_argument("make_box: need at least one cell per direction");
  for (int d = 0; d < s.dim; ++d)
    if (!(s.hi[d] > s.lo[d])) throw std::invalid_argument("make_box: empty box");

  Mesh m;
  m.dim = s.dim;
  const Index px = nx + 1, py = ny + 1, pz = nz + 1;
  auto node = [&](Index i, Index j, Index k) { return i + px * (j + py * k); };
  m.points.resize(px * py * pz, 3);
  for (Index k = 0; k < pz; ++k)
    for (Index j = 0; j < py; ++j)
      for (Index i = 0; i < px; ++i) {
        Index n = node(i, j, k);
        m.points(n, 0) = s.lo[0] + (s.hi[0] - s.lo[0]) * double(i) / nx;
        m.points(n, 1) = s.lo[1] + (s.hi[1] - s.lo[1]) * double(j) / ny;
        m.points(n, 2) = s.dim == 3 ? s.lo[2] + (s.hi[2] - s.lo[2]) * double(k) / nz : 0.0;
      }

  CellBlock cells;
  if (s.dim == 2) {
    const Index nc = Index(nx) * ny;
    cells.type = s.simplex ? CellType::Triangle : CellType::Quadrilateral;
    cells.conn.resize(s.simplex ? 2 * nc : nc, s.simplex ? 3 : 4);
    Index e = 0;
    for (Index j = 0; j < ny; ++j)
      for (Index i = 0; i < nx; ++i) {
        Index q[4] = {node(i, j, 0), node(i + 1, j, 0), node(i + 1, j + 1, 0), node(i, j + 1, 0)};
        if (s.simplex) {
          cells.conn.row(e++) << q[0], q[1], q[2];
          cells.conn.row(e++) << q[0], q[2], q[3];
        } else {
          cells.conn.row(e++) << q[0], q[1], q[2], q[3];
        }
      }
  } else {
    const Index nc = Index(nx) * ny * nz;
    cells.type = s.simplex ? CellType::Tetrahedron : CellType::Hexahedron;
    cells.conn.resize(s.simplex ? 6 * nc : nc, s.simplex ? 4 : 8);
    Index e = 0;
    for (Index k = 0; k < nz; ++k)
      for (Index j = 0; j < ny; ++j)
        for (Index i = 0; i < nx; ++i) {
          Index h[8] = {node(i, j, k),         node(i + 1, j, k),     node(i + 1, j + 1, k),
                        node(i, j + 1, k),     node(i, j, k + 1),     node(i + 1, j, k + 1),
                        node(i + 1, j + 1, k + 1), node(i, j + 1, k + 1)};
          if (s.simplex) {
            for (const auto& t : kKuhnTets) cells.conn.row(e++) << h[t[0]], h[t[1]], h[t[2]], h[t[3]];
          } else {
            for (int a = 0; a < 8; ++a) cells.conn(e, a) = h[a];
            ++e;
          }
        }
  }
  if (s.simplex) orient_cells_positive(m.points, cells);
  m.cells.push_back(std::move(cells));
  std::vector<Index> all(m.num_cells());
  for (Index c = 0; c < m.num_cells(); ++c) all[c] = c;
  m.regions["domain"] = std::move(all);

  // Boundary facets, outward-oriented (counter-clockwise seen from outside).
  CellBlock facets;
  std::vector<std::pair<std::string, std::vector<std::array<Index, 4>>>> sides;
  if (s.dim == 2) {
    facets.type = CellType::Line;
    std::vector<std::array<Index, 4>> left, right, bottom, top;
    for (Index j = 0; j < ny; ++j) {
      left.push_back({node(0, j + 1, 0), node(0, j, 0), -1, -1});
      right.push_back({node(nx, j, 0), node(nx, j + 1, 0), -1, -1});
    }
    for (Index i = 0; i < nx; ++i) {
      bottom.push_back({node(i, 0, 0), node(i + 1, 0, 0), -1, -1});
      top.push_back({node(i + 1, ny, 0), node(i, ny, 0), -1, -1});
    }
    sides = {{"left", left}, {"right", right}, {"bottom", bottom}, {"top", top}};
  } else {
    facets.type = s.simplex ? CellType::Triangle : CellType::Quadrilateral;
    std::vector<std::array<Index, 4>> left, right, bottom, top, front, back;
    for (Index k = 0; k < nz; ++k)
      for (Index j = 0; j < ny; ++j) {
        left.push_back({node(0, j, k), node(0, j, k + 1), node(0, j + 1, k + 1), node(0, j + 1, k)});
        right.push_back({node(nx, j, k), node(nx, j + 1, k), node(nx, j + 1, k + 1), node(nx, j, k + 1)});
      }
    for (Index k = 0; k < nz; ++k)
      for (Index i = 0; i < nx; ++i) {
        bottom.push_back({node(i, 0, k), node(i + 1, 0, k), node(i + 1, 0, k + 1), node(i, 0, k + 1)});
        top.push_back({node(i, ny, k), node(i, ny, k + 1), node(i + 1, ny, k + 1), node(i + 1, ny, k)});
      }
    for (Index j = 0; j < ny; ++j)
      for (Index i = 0; i < nx; ++i) {
        front.push_back({node(i, j, 0), node(i, j + 1, 0), node(i + 1, j + 1, 0), node(i + 1, j, 0)});
        back.push_back({node(i, j, nz), node(i + 1, j, nz), node(i + 1, j + 1, nz), node(i, j + 1, nz)});
      }
    sides = {{"left", left}, {"right", right}, {"bottom", bottom},
             {"top", top},   {"front", front}, {"back", back}};
  }
  std::vector<std::array<Index, 4>> rows;
  for (auto& [name, fs] : sides) {
    std::vector<Index> ids;
    for (const auto& f : fs) {
      if (facets.type == CellType::Triangle) {
        // split along the diagonal through the face's lowest corner (matches the Kuhn tets)
        int low = 0;
        for (int a = 1; a < 4; ++a)
          if (m.points.row(f[a]).sum() < m.points.row(f[low]).sum()) low = a;
        const Index a0 = f[low], a1 = f[(low + 1) % 4], a2 = f[(low + 2) % 4], a3 = f[(low + 3) % 4];
        ids.push_back(Index(rows.size()));
        rows.push_back({a0, a1, a2, -1});
        ids.push_back(Index(rows.size()));
        rows.push_back({a0, a2, a3, -1});
      } else {
        ids.push_back(Index(rows.size()));
        rows.push_back(f);
      }
    }
    m.boundaries[name] = std::move(ids);
  }
  const int k = nodes_per_cell(facets.type);
  facets.conn.resize(Index(rows.size()), k);
  for (Index r = 0; r < Index(rows.size()); ++r)
    for (int a = 0; a < k; ++a) facets.conn(r, a) = rows[r][a];
  m.facets.push_back(std::move(facets));
  return m;
}

double box_memory_bytes(const BoxSpec& spec) {
  double n_points = 1, n_cells = 1, n_facets = 0;
  for (int d = 0; d < spec.dim; ++d) n_points *= spec.n[d] + 1.0, n_cells *= spec.n[d];
  for (int d = 0; d < spec.dim; ++d) n_facets += 2 * n_cells / spec.n[d];
  if (spec.simplex) n_cells *= spec.dim == 2 ? 2 : 6, n_facets *= 2;
  const double per_cell = spec.simplex ? spec.dim + 1 : (1 << spec.dim);
  return 2 * (n_points * 3 * 8 + n_cells * (per_cell + 1) * 8 + n_facets * (spec.dim + 2) * 8);
}

}  // namespace fracfsi
