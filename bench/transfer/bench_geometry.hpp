// The mesh pairs of the transfer benchmark, shared by bench_transfer.cpp (fracfsi) and
// dealii/dealii_coupling.cc (the deal.II peer) so that both assemble on the *same* meshes and
// compare against the same exact numbers. Header-only, standard library only (the deal.II peer
// must not depend on the fracfsi library, and fracfsi must not depend on deal.II).
//
//   background (source V)    the unit square/cube [0,1]^d, nb^d quadrilaterals/hexahedra,
//                            nb = 2n (deal.II: GridGenerator::subdivided_hyper_rectangle).
//   immersed (destination W) a square/cube of side L = 0.5 split into n^d boxes, each split into
//                            2 triangles / 6 Kuhn tetrahedra, rotated about its centre c by R
//                            (2D: 0.3 rad; 3D: 0.3 rad about (1,2,3)/sqrt(14)), so cell sizes of
//                            the two meshes match (h = 0.5/n) and no face is aligned.
//   geometry "cross"         c = (0.5, 0.9[, 0.9]): the immersed box sticks out through the top
//                            face (y = 1 in 2D, z = 1 in 3D) of the background, and only there;
//                            the overlap is the box cut by one plane, known in closed form.
//   geometry "inside"        c = (0.5, 0.5[, 0.5]): the immersed box lies inside the background
//                            (half-diagonal L sqrt(d)/2 < 0.5); overlap = L^d.
//
// Destination (target) cell counts: 2 n^2 triangles, 6 n^3 tetrahedra.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace fracfsi_bench {

constexpr double kSide = 0.5;  // L, side of the immersed square/cube

struct Geometry {
  int dim = 3;
  int n = 8;           // immersed boxes per direction; background nb = 2n
  bool cross = true;   // "cross" or "inside"
  int nb() const { return 2 * n; }
  std::array<double, 3> centre() const {
    if (cross) return dim == 2 ? std::array<double, 3>{{0.5, 0.9, 0.0}} : std::array<double, 3>{{0.5, 0.5, 0.9}};
    return dim == 2 ? std::array<double, 3>{{0.5, 0.5, 0.0}} : std::array<double, 3>{{0.5, 0.5, 0.5}};
  }
  // Rotation matrix R (row-major 3x3; identity on z in 2D).
  std::array<std::array<double, 3>, 3> rotation() const {
    const double t = 0.3, c = std::cos(t), s = std::sin(t);
    if (dim == 2) {
      std::array<std::array<double, 3>, 3> R2{};
      R2[0] = {{c, -s, 0}}, R2[1] = {{s, c, 0}}, R2[2] = {{0, 0, 1}};
      return R2;
    }
    const double l = std::sqrt(14.0), k[3] = {1 / l, 2 / l, 3 / l};
    std::array<std::array<double, 3>, 3> R;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) R[i][j] = (i == j ? c : 0.0) + (1 - c) * k[i] * k[j];
    R[0][1] -= s * k[2], R[0][2] += s * k[1], R[1][0] += s * k[2];
    R[1][2] -= s * k[0], R[2][0] -= s * k[1], R[2][1] += s * k[0];
    return R;
  }
  long long dst_cells() const { return dim == 2 ? 2LL * n * n : 6LL * n * n * n; }
  long long src_cells() const { return dim == 2 ? 1LL * nb() * nb() : 1LL * nb() * nb() * nb(); }
};

// Simplex mesh of the immersed box: points (x,y,z; z = 0 in 2D) and connectivity (3 or 4 nodes
// per cell, positively oriented).
struct SimplexMesh {
  std::vector<std::array<double, 3>> points;
  std::vector<std::int64_t> cells;  // flat, nodes_per_cell() per cell
  int dim = 3;
  int nodes_per_cell() const { return dim + 1; }
  std::int64_t num_cells() const { return std::int64_t(cells.size()) / nodes_per_cell(); }
};

inline SimplexMesh immersed_mesh(const Geometry& g) {
  SimplexMesh m;
  m.dim = g.dim;
  const int n = g.n, nz = g.dim == 3 ? n : 0;
  const std::int64_t px = n + 1, py = n + 1;
  auto node = [&](std::int64_t i, std::int64_t j, std::int64_t k) { return i + px * (j + py * k); };
  const auto R = g.rotation();
  const auto c = g.centre();
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        const double u[3] = {kSide * (double(i) / n - 0.5), kSide * (double(j) / n - 0.5),
                             g.dim == 3 ? kSide * (double(k) / n - 0.5) : 0.0};
        std::array<double, 3> x;
        for (int a = 0; a < 3; ++a) x[a] = c[a] + R[a][0] * u[0] + R[a][1] * u[1] + R[a][2] * u[2];
        if (g.dim == 2) x[2] = 0;
        m.points.push_back(x);
      }
  if (g.dim == 2) {
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const std::int64_t q[4] = {node(i, j, 0), node(i + 1, j, 0), node(i + 1, j + 1, 0), node(i, j + 1, 0)};
        // counter-clockwise in the unrotated frame, and a rotation keeps orientation
        m.cells.insert(m.cells.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
      }
  } else {
    // Kuhn subdivision (as lib/mesh/box.cpp): all six tets share the box diagonal 0-6.
    static const int kKuhn[6][4] = {{0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6}, {0, 7, 4, 6}, {0, 4, 5, 6}, {0, 5, 1, 6}};
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const std::int64_t h[8] = {node(i, j, k),         node(i + 1, j, k),         node(i + 1, j + 1, k),
                                     node(i, j + 1, k),     node(i, j, k + 1),         node(i + 1, j, k + 1),
                                     node(i + 1, j + 1, k + 1), node(i, j + 1, k + 1)};
          for (const auto& t : kKuhn) {
            std::int64_t v[4] = {h[t[0]], h[t[1]], h[t[2]], h[t[3]]};
            // orient positively
            const auto& p0 = m.points[size_t(v[0])];
            double J[3][3];
            for (int a = 0; a < 3; ++a)
              for (int b = 0; b < 3; ++b) J[a][b] = m.points[size_t(v[b + 1])][a] - p0[a];
            const double det = J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) -
                               J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
                               J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
            if (det < 0) std::swap(v[1], v[2]);
            m.cells.insert(m.cells.end(), v, v + 4);
          }
        }
  }
  return m;
}

// Exact overlap |box ∩ [0,1]^d|. For "cross" only the top face cuts the box (asserted by the
// extents), so the overlap is {u in [0,1]^d : a.u <= b}, scaled by L^d, with a = L R^T e_top and
// b = 1 - c_top + sum(a)/2; for a_i > 0 (flip u_i -> 1 - u_i otherwise)
//   |{u in [0,1]^d : a.u <= b}| = 1/(d! prod a_i) sum_{v in {0,1}^d} (-1)^|v| max(0, b - a.v)^d.
inline double exact_overlap(const Geometry& g) {
  const int d = g.dim;
  const double full = std::pow(kSide, d);
  const auto R = g.rotation();
  const auto c = g.centre();
  // extents of the rotated box per axis
  for (int ax = 0; ax < d; ++ax) {
    double half = 0;
    for (int i = 0; i < d; ++i) half += 0.5 * kSide * std::abs(R[ax][i]);
    const bool top = g.cross && ax == d - 1;
    if (c[ax] - half <= 0 || (!top && c[ax] + half >= 1) || (top && !(c[ax] - half < 1 && c[ax] + half > 1)))
      throw std::logic_error("bench geometry: immersed box extents do not match the geometry");
  }
  if (!g.cross) return full;
  const int t = d - 1;
  double a[3], b = 1 - c[t];
  for (int i = 0; i < d; ++i) a[i] = kSide * R[t][i], b += 0.5 * a[i];
  for (int i = 0; i < d; ++i)
    if (a[i] < 0) b -= a[i], a[i] = -a[i];
  double s = 0, fact = 1, prod = 1;
  for (int i = 0; i < d; ++i) fact *= i + 1, prod *= a[i];
  for (int v = 0; v < (1 << d); ++v) {
    double av = 0;
    int bits = 0;
    for (int i = 0; i < d; ++i)
      if (v & (1 << i)) av += a[i], ++bits;
    const double r = std::max(0.0, b - av);
    s += (bits % 2 ? -1.0 : 1.0) * std::pow(r, d);
  }
  return full * s / (fact * prod);
}

// The moment test field on background nodes: f(x) = x^2 + y^2 (+ z^2). Its Q1 interpolant has
// kinks across every background face, so  sum_ij M_ij f_i = int_overlap I_h f  is integrated
// exactly by quadrature on the exact intersections and only approximately by quadrature on the
// immersed cells.
inline double moment_field(const double* x, int dim) {
  double s = 0;
  for (int a = 0; a < dim; ++a) s += x[a] * x[a];
  return s;
}

inline Geometry parse_geometry(int dim, int n, const std::string& kind) {
  if (dim != 2 && dim != 3) throw std::invalid_argument("dim must be 2 or 3");
  if (n < 1) throw std::invalid_argument("n must be >= 1");
  if (kind != "cross" && kind != "inside") throw std::invalid_argument("geometry must be cross|inside");
  Geometry g;
  g.dim = dim, g.n = n, g.cross = kind == "cross";
  return g;
}

}  // namespace fracfsi_bench
