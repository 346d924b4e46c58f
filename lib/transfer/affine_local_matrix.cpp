#include "transfer/affine_local_matrix.hpp"

#include <stdexcept>

namespace fracfsi {

namespace {

// P1/Q1 shape values at reference point xi (the formulas of fe/lagrange.cpp shape_values).
template <CellType T>
struct Shape;
template <>
struct Shape<CellType::Triangle> {
  static constexpr int n = 3, dim = 2;
  static void eval(const double* x, double* N) { N[0] = 1 - x[0] - x[1], N[1] = x[0], N[2] = x[1]; }
};
template <>
struct Shape<CellType::Tetrahedron> {
  static constexpr int n = 4, dim = 3;
  static void eval(const double* x, double* N) {
    N[0] = 1 - x[0] - x[1] - x[2], N[1] = x[0], N[2] = x[1], N[3] = x[2];
  }
};
template <>
struct Shape<CellType::Quadrilateral> {
  static constexpr int n = 4, dim = 2;
  static void eval(const double* x, double* N) {
    const double a = 1 - x[0], b = 1 - x[1];
    N[0] = a * b, N[1] = x[0] * b, N[2] = x[0] * x[1], N[3] = a * x[1];
  }
};
template <>
struct Shape<CellType::Hexahedron> {
  static constexpr int n = 8, dim = 3;
  static void eval(const double* x, double* N) {
    const double a = 1 - x[0], b = 1 - x[1], c = 1 - x[2];
    const double ab = a * b, xb = x[0] * b, xy = x[0] * x[1], ay = a * x[1];
    N[0] = ab * c, N[1] = xb * c, N[2] = xy * c, N[3] = ay * c;
    N[4] = ab * x[2], N[5] = xb * x[2], N[6] = xy * x[2], N[7] = ay * x[2];
  }
};

// Simplex access: vertices (as 3 coordinates) and signed measure.
inline void vertex(const geom::Tet& t, int a, double x[3]) { x[0] = t.v[a].x, x[1] = t.v[a].y, x[2] = t.v[a].z; }
inline void vertex(const geom::Triangle2& t, int a, double x[3]) { x[0] = t.v[a].x, x[1] = t.v[a].y, x[2] = 0; }
inline double weight(const geom::Tet& t) { return t.w; }
inline double weight(const geom::Triangle2& t) { return t.area; }
template <class S>
constexpr int kVertices = 4;
template <>
constexpr int kVertices<geom::Triangle2> = 3;

// Reference coordinates xi = J (x - x0) of an affine cell.
struct Affine {
  double x0[3], J[3][3];
  explicit Affine(const CellEvaluator& e) {
    for (int r = 0; r < 3; ++r) {
      x0[r] = e.origin()(r);
      for (int c = 0; c < 3; ++c) J[r][c] = e.inverse_jacobian()(r, c);
    }
  }
  template <int D>
  void map(const double x[3], double* xi) const {
    const double d[3] = {x[0] - x0[0], x[1] - x0[1], x[2] - x0[2]};
    for (int r = 0; r < D; ++r) xi[r] = J[r][0] * d[0] + J[r][1] * d[1] + J[r][2] * d[2];
  }
};

template <CellType TW, CellType TV, class S>
[[gnu::always_inline]] inline void kernel(const Affine& aw, const Affine& av, const S* s, std::size_t n, const geom::SimplexRule& rule,
            double acc[kMaxCellNodes][kMaxCellNodes]) {
  using W = Shape<TW>;
  using V = Shape<TV>;
  constexpr int NS = kVertices<S>;
  const int nq = rule.size();
  const double* L = rule.bary.data();
  const double* R = rule.w.data();
  double a[W::n][V::n] = {};
  for (std::size_t t = 0; t < n; ++t) {
    double rw[NS][3], rv[NS][3];  // reference coordinates of the simplex vertices in both cells
    for (int k = 0; k < NS; ++k) {
      double x[3];
      vertex(s[t], k, x);
      aw.map<W::dim>(x, rw[k]);
      av.map<V::dim>(x, rv[k]);
    }
    const double m = weight(s[t]);
    for (int q = 0; q < nq; ++q) {
      const double* l = L + NS * q;
      double xw[3] = {}, xv[3] = {};
      for (int k = 0; k < NS; ++k) {
        for (int d = 0; d < W::dim; ++d) xw[d] += l[k] * rw[k][d];
        for (int d = 0; d < V::dim; ++d) xv[d] += l[k] * rv[k][d];
      }
      double Nw[W::n], Nv[V::n];
      W::eval(xw, Nw);
      V::eval(xv, Nv);
      const double wq = R[q] * m;
      for (int k = 0; k < W::n; ++k) {
        const double c = wq * Nw[k];
        for (int i = 0; i < V::n; ++i) a[k][i] += c * Nv[i];
      }
    }
  }
  for (int k = 0; k < W::n; ++k)
    for (int i = 0; i < V::n; ++i) acc[k][i] += a[k][i];
}

template <CellType TW, class S>
[[gnu::always_inline]] inline void dispatch_v(const Affine& aw, const CellEvaluator& v, const S* s, std::size_t n, const geom::SimplexRule& r,
                double acc[kMaxCellNodes][kMaxCellNodes]) {
  const Affine av(v);
  switch (v.type()) {
    case CellType::Triangle: return kernel<TW, CellType::Triangle>(aw, av, s, n, r, acc);
    case CellType::Quadrilateral: return kernel<TW, CellType::Quadrilateral>(aw, av, s, n, r, acc);
    case CellType::Tetrahedron: return kernel<TW, CellType::Tetrahedron>(aw, av, s, n, r, acc);
    case CellType::Hexahedron: return kernel<TW, CellType::Hexahedron>(aw, av, s, n, r, acc);
    default: throw std::invalid_argument("affine_local_matrix: source cell is not a triangle/quad/tet/hex");
  }
}

template <class S>
[[gnu::always_inline]] inline void dispatch(const CellEvaluator& w, const CellEvaluator& v, const S* s, std::size_t n, const geom::SimplexRule& r,
              double acc[kMaxCellNodes][kMaxCellNodes]) {
  const Affine aw(w);
  switch (w.type()) {
    case CellType::Triangle: return dispatch_v<CellType::Triangle>(aw, v, s, n, r, acc);
    case CellType::Quadrilateral: return dispatch_v<CellType::Quadrilateral>(aw, v, s, n, r, acc);
    case CellType::Tetrahedron: return dispatch_v<CellType::Tetrahedron>(aw, v, s, n, r, acc);
    case CellType::Hexahedron: return dispatch_v<CellType::Hexahedron>(aw, v, s, n, r, acc);
    default: throw std::invalid_argument("affine_local_matrix: destination cell is not a triangle/quad/tet/hex");
  }
}

}  // namespace

// Compiled twice (x86-64 baseline and AVX2/FMA), picked at load time: the hot loop of 3D transfers.
[[gnu::target_clones("default", "arch=x86-64-v3")]]
void affine_local_matrix(const CellEvaluator& w, const CellEvaluator& v, const geom::Tet* s, std::size_t n,
                         const geom::SimplexRule& rule, double acc[kMaxCellNodes][kMaxCellNodes]) {
  dispatch(w, v, s, n, rule, acc);
}
[[gnu::target_clones("default", "arch=x86-64-v3")]]
void affine_local_matrix(const CellEvaluator& w, const CellEvaluator& v, const geom::Triangle2* s, std::size_t n,
                         const geom::SimplexRule& rule, double acc[kMaxCellNodes][kMaxCellNodes]) {
  dispatch(w, v, s, n, rule, acc);
}

}  // namespace fracfsi
