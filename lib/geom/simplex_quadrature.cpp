#include "geom/simplex_quadrature.hpp"

#include "fe/quadrature.hpp"

#include <cmath>
#include <utility>
#include <stdexcept>
#include <string>

namespace fracfsi::geom {

namespace {

// Convert a reference rule of lib/fe/quadrature.hpp to barycentric form, weights summing to 1.
SimplexRule from_fe(CellType type, int dim, int order) {
  const QuadratureRule q = rule(type, order);
  const double meas = reference_measure(type);
  SimplexRule r;
  r.dim = dim;
  r.order = order;
  for (Index i = 0; i < q.size(); ++i) {
    double s = 1.0;
    for (int d = 0; d < dim; ++d) s -= q.points(i, d);
    r.bary.push_back(s);
    for (int d = 0; d < dim; ++d) r.bary.push_back(q.points(i, d));
    r.w.push_back(q.weights[i] / meas);
  }
  return r;
}

SimplexRule make_line_rule(int order) { return from_fe(CellType::Line, 1, order); }

SimplexRule make_triangle_rule(int order) {
  SimplexRule r;
  r.dim = 2;
  r.order = order;
  if (order <= 1) {
    r.bary = {1.0 / 3, 1.0 / 3, 1.0 / 3};
    r.w = {1.0};
  } else if (order == 2) {
    const double a = 2.0 / 3, b = 1.0 / 6;
    r.bary = {a, b, b, b, a, b, b, b, a};
    r.w = {1.0 / 3, 1.0 / 3, 1.0 / 3};
  } else {
    r = from_fe(CellType::Triangle, 2, order);
  }
  return r;
}

SimplexRule make_tet_rule(int order) {
  SimplexRule r;
  r.dim = 3;
  r.order = order;
  if (order <= 1) {
    r.bary = {0.25, 0.25, 0.25, 0.25};
    r.w = {1.0};
  } else if (order == 2) {
    const double a = 0.5854101966249685, b = 0.1381966011250105;  // (5 +- 3 sqrt 5) / 20
    r.bary = {a, b, b, b, b, a, b, b, b, b, a, b, b, b, b, a};
    r.w = {0.25, 0.25, 0.25, 0.25};
  } else if (order == 4 || order == 5) {
    // 14 points, degree 5, positive weights (Walkington 2000, "Quadrature on simplices of arbitrary
    // dimension", rule 5; also Keast 1986): 27 points of the collapsed rule otherwise. Orbits
    // (a,a,a,1-3a) x 4 twice and (b,b,1/2-b,1/2-b) x 6; weights for the unit measure.
    const double a1 = 0.0927352503108912, w1 = 0.01224884051939366 * 6;
    const double a2 = 0.3108859192633006, w2 = 0.01878132095300264 * 6;
    const double b = 0.0455037041256496, w3 = 0.007091003462846911 * 6;
    for (const auto& [a, w] : {std::pair<double, double>{a1, w1}, {a2, w2}})
      for (int k = 0; k < 4; ++k) {
        for (int j = 0; j < 4; ++j) r.bary.push_back(j == k ? 1 - 3 * a : a);
        r.w.push_back(w);
      }
    const double c = 0.5 - b;
    const int pairs[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
    for (const auto& pr : pairs) {
      for (int j = 0; j < 4; ++j) r.bary.push_back(j == pr[0] || j == pr[1] ? b : c);
      r.w.push_back(w3);
    }
  } else {
    r = from_fe(CellType::Tetrahedron, 3, order);
  }
  return r;
}

template <SimplexRule (*Make)(int)>
const SimplexRule& cached_rule(int order) {
  static const std::vector<SimplexRule> rules = [] {
    std::vector<SimplexRule> v;
    for (int p = 0; p <= kMaxQuadratureOrder; ++p) v.push_back(Make(p));
    return v;
  }();
  if (order > kMaxQuadratureOrder)
    throw std::invalid_argument("geom: quadrature order " + std::to_string(order) + " > " +
                                std::to_string(kMaxQuadratureOrder));
  return rules[order < 0 ? 0 : order];
}

}  // namespace

const SimplexRule& line_rule(int order) { return cached_rule<make_line_rule>(order); }
const SimplexRule& triangle_rule(int order) { return cached_rule<make_triangle_rule>(order); }
const SimplexRule& tet_rule(int order) { return cached_rule<make_tet_rule>(order); }

void append_quadrature(const Tet* tets, std::size_t n, int order, std::vector<QuadPoint>& out) {
  const SimplexRule& r = tet_rule(order);
  const std::size_t q = std::size_t(r.size());
  const double* L = r.bary.data();
  const double* W = r.w.data();
  const std::size_t n0 = out.size();
  out.resize(n0 + n * q);  // one size check per call (capacity is kept across calls)
  QuadPoint* o = out.data() + n0;
  for (std::size_t t = 0; t < n; ++t) {
    const Tet& T = tets[t];
    for (std::size_t i = 0; i < q; ++i, ++o) {
      const double* l = L + 4 * i;
      o->x = l[0] * T.v[0] + l[1] * T.v[1] + l[2] * T.v[2] + l[3] * T.v[3];
      o->w = W[i] * T.w;
    }
  }
}

void append_quadrature(const Triangle2* tris, std::size_t n, int order, std::vector<QuadPoint>& out) {
  const SimplexRule& r = triangle_rule(order);
  const int q = r.size();
  for (std::size_t t = 0; t < n; ++t) {
    const Triangle2& T = tris[t];
    for (int i = 0; i < q; ++i) {
      const double* l = r.bary.data() + 3 * i;
      const Vec2 x = l[0] * T.v[0] + l[1] * T.v[1] + l[2] * T.v[2];
      out.push_back({{x.x, x.y, 0.0}, r.w[i] * T.area});
    }
  }
}

void append_quadrature(const Triangle3* tris, std::size_t n, int order, std::vector<QuadPoint>& out) {
  const SimplexRule& r = triangle_rule(order);
  const int q = r.size();
  for (std::size_t t = 0; t < n; ++t) {
    const Triangle3& T = tris[t];
    for (int i = 0; i < q; ++i) {
      const double* l = r.bary.data() + 3 * i;
      out.push_back({l[0] * T.v[0] + l[1] * T.v[1] + l[2] * T.v[2], r.w[i] * T.area});
    }
  }
}

}  // namespace fracfsi::geom
