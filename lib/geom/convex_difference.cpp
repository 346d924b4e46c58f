#include "geom/convex_difference.hpp"

#include <algorithm>
#include <stdexcept>

#include "geom/simplex_quadrature.hpp"

namespace fracfsi::geom {

namespace {

// Uniform vertex access for the subtraction template.
int nverts(const Polygon2& p) { return p.n; }
Vec2 vert(const Polygon2& p, int i) { return p.v[i]; }
int nverts(const Polygon3& p) { return p.n; }
Vec3 vert(const Polygon3& p, int i) { return p.v[i]; }
int nverts(const Polyhedron& p) { return p.num_vertices(); }
Vec3 vert(const Polyhedron& p, int i) { return p.vertex(i); }
int nverts(const Segment2&) { return 2; }
Vec2 vert(const Segment2& s, int i) { return i == 0 ? s.a : s.b; }
bool clip_piece(Polygon2& p, const Line2& l, double tol) { return clip(p, l, tol); }
bool clip_piece(Polygon3& p, const Plane& l, double tol) { return clip(p, l, tol); }
bool clip_piece(Polyhedron& p, const Plane& l, double) { return p.clip(l); }
bool clip_piece(Segment2& p, const Line2& l, double) { return clip(p, l); }

constexpr int kMaxPlanes = 8;

template <class P, class H>
Overlap subtract_any(const P& p, const H* planes, int n, double tol, double min_measure, std::vector<P>& out) {
  double lo[kMaxPlanes];
  const int m = nverts(p);
  for (int k = 0; k < n; ++k) {
    double a = 1e300, b = -1e300;
    for (int i = 0; i < m; ++i) {
      const double s = signed_distance(planes[k], vert(p, i));
      a = std::min(a, s), b = std::max(b, s);
    }
    if (b <= tol) {  // outside (or on) plane k: disjoint from the convex set
      out.push_back(p);
      return Overlap::Disjoint;
    }
    lo[k] = a;
  }
  bool inside = true;
  for (int k = 0; k < n; ++k) inside &= lo[k] >= -tol;
  if (inside) return Overlap::Contained;
  for (int k = 0; k < n; ++k) {
    if (lo[k] >= -tol) continue;  // nothing of p outside plane k
    P q = p;
    bool ok = clip_piece(q, flipped(planes[k]), tol);
    for (int j = 0; ok && j < k; ++j)
      if (lo[j] < -tol) ok = clip_piece(q, planes[j], tol);
    if (ok && measure(q) > min_measure) out.push_back(q);
  }
  return Overlap::Cut;
}

// Sutherland-Hodgman pass for one half-space, then merge consecutive vertices closer than tol.
template <class V, class H>
int clip_polygon(V* v, int n, const H& l, double tol) {
  V buf[kMaxPolygonVertices + 2];
  double sd[kMaxPolygonVertices];
  int nin = 0;
  for (int i = 0; i < n; ++i) {
    sd[i] = signed_distance(l, v[i]);
    nin += sd[i] >= 0.0;
  }
  if (nin == n) return n;
  if (nin == 0) return 0;
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const int j = i + 1 == n ? 0 : i + 1;
    const bool in_i = sd[i] >= 0.0, in_j = sd[j] >= 0.0;
    if (in_i) buf[m++] = v[i];
    if (in_i != in_j) {  // interpolate from the inside end: weight in [0, 1)
      const int a = in_i ? i : j, b = in_i ? j : i;
      const double t = sd[a] / (sd[a] - sd[b]);
      buf[m++] = v[a] + t * (v[b] - v[a]);
    }
    if (m > kMaxPolygonVertices) throw std::length_error("geom::clip: polygon capacity exceeded");
  }
  // merge (cyclically) consecutive vertices closer than tol
  const double tol2 = tol * tol;
  int k = 0;
  for (int i = 0; i < m; ++i) {
    if (k > 0) {
      const V d = buf[i] - v[k - 1];
      if (dot(d, d) <= tol2) continue;
    }
    v[k++] = buf[i];
  }
  while (k > 1) {
    const V d = v[k - 1] - v[0];
    if (dot(d, d) > tol2) break;
    --k;
  }
  return k;
}

template <class P, class H>
bool split_any(const P& p, const H& pl, double tol, double min_measure, std::vector<P>& out) {
  double a = 1e300, b = -1e300;
  for (int i = 0; i < nverts(p); ++i) {
    const double s = signed_distance(pl, vert(p, i));
    a = std::min(a, s), b = std::max(b, s);
  }
  if (a >= -tol || b <= tol) {
    out.push_back(p);
    return false;
  }
  P q = p;
  if (clip_piece(q, pl, tol) && measure(q) > min_measure) out.push_back(q);
  q = p;
  if (clip_piece(q, flipped(pl), tol) && measure(q) > min_measure) out.push_back(q);
  return true;
}

Vec3 to3(Vec2 v) { return {v.x, v.y, 0.0}; }
Vec3 to3(Vec3 v) { return v; }

template <class P>
Aabb box_any(const P& p) {
  Aabb b;
  for (int i = 0; i < nverts(p); ++i) b.add(to3(vert(p, i)));
  return b;
}

template <class P>
Vec3 mean_any(const P& p) {
  Vec3 c{0, 0, 0};
  const int n = nverts(p);
  for (int i = 0; i < n; ++i) c = c + to3(vert(p, i));
  return n > 0 ? (1.0 / n) * c : c;
}

}  // namespace

bool split(const Polygon2& p, const Line2& l, double tol, double min_measure, std::vector<Polygon2>& out) {
  return split_any(p, l, tol, min_measure, out);
}
bool split(const Polyhedron& p, const Plane& pl, double tol, double min_measure, std::vector<Polyhedron>& out) {
  return split_any(p, pl, tol, min_measure, out);
}
Aabb bounding_box(const Polygon2& p) { return box_any(p); }
Aabb bounding_box(const Polyhedron& p) { return box_any(p); }
Vec3 vertex_mean(const Polygon2& p) { return mean_any(p); }
Vec3 vertex_mean(const Polyhedron& p) { return mean_any(p); }

Line2 line_left_of(Vec2 a, Vec2 b) {
  const Vec2 t = b - a;
  const double len = norm(t);
  Line2 l;
  if (!(len > 0.0)) return l;
  l.n = {-t.y / len, t.x / len};
  l.d = -dot(l.n, a);
  return l;
}

double measure(const Polygon3& p) {
  Vec3 s{0, 0, 0};
  for (int i = 1; i + 1 < p.n; ++i) s = s + cross(p.v[i] - p.v[0], p.v[i + 1] - p.v[0]);
  return 0.5 * norm(s);
}

bool clip(Segment2& s, const Line2& l) {
  const double da = signed_distance(l, s.a), db = signed_distance(l, s.b);
  if (da < 0 && db < 0) return false;
  if (da < 0) s.a = s.b + (db / (db - da)) * (s.a - s.b);
  if (db < 0) s.b = s.a + (da / (da - db)) * (s.b - s.a);
  return norm(s.b - s.a) > 0.0;
}

bool clip(Polygon2& p, const Line2& l, double tol) {
  p.n = clip_polygon(p.v, p.n, l, tol);
  if (p.n < 3) p.n = 0;
  return p.n >= 3;
}

bool clip(Polygon3& p, const Plane& pl, double tol) {
  p.n = clip_polygon(p.v, p.n, pl, tol);
  if (p.n < 3) p.n = 0;
  return p.n >= 3;
}

Overlap subtract(const Polygon2& p, const Line2* planes, int n, double tol, double min_measure,
                 std::vector<Polygon2>& out) {
  return subtract_any(p, planes, n, tol, min_measure, out);
}
Overlap subtract(const Polyhedron& p, const Plane* planes, int n, double tol, double min_measure,
                 std::vector<Polyhedron>& out) {
  return subtract_any(p, planes, n, tol, min_measure, out);
}
Overlap subtract(const Segment2& p, const Line2* planes, int n, double tol, double min_measure,
                 std::vector<Segment2>& out) {
  return subtract_any(p, planes, n, tol, min_measure, out);
}
Overlap subtract(const Polygon3& p, const Plane* planes, int n, double tol, double min_measure,
                 std::vector<Polygon3>& out) {
  return subtract_any(p, planes, n, tol, min_measure, out);
}

void split_large(std::vector<Polygon2>& pieces, int max_vertices, double min_measure) {
  const std::size_t n0 = pieces.size();
  for (std::size_t i = 0; i < n0; ++i) {
    if (pieces[i].n <= max_vertices) continue;
    const Polygon2 p = pieces[i];
    pieces[i].n = 0;
    for (int k = 1; k + 1 < p.n; ++k) {
      Polygon2 t;
      t.n = 3, t.v[0] = p.v[0], t.v[1] = p.v[k], t.v[2] = p.v[k + 1];
      if (area(t) > min_measure) pieces.push_back(t);
    }
  }
  pieces.erase(std::remove_if(pieces.begin(), pieces.end(), [](const Polygon2& p) { return p.n == 0; }),
               pieces.end());
}

void split_large(std::vector<Polyhedron>& pieces, int max_vertices, double min_measure) {
  const std::size_t n0 = pieces.size();
  std::vector<char> drop(n0, 0);
  for (std::size_t i = 0; i < n0; ++i) {
    if (pieces[i].num_vertices() <= max_vertices) continue;
    drop[i] = 1;
    const Polyhedron p = pieces[i];
    p.for_each_tet([&](Vec3 a, Vec3 b, Vec3 c, Vec3 d, double vol) {
      if (!(vol > min_measure)) return;
      const Vec3 v[4] = {a, b, c, d};
      Polyhedron t;
      t.init_tet(v);
      pieces.push_back(t);
    });
  }
  std::size_t k = 0;
  for (std::size_t i = 0; i < pieces.size(); ++i)
    if (i >= n0 || !drop[i]) {
      if (k != i) pieces[k] = pieces[i];
      ++k;
    }
  pieces.resize(k);
}

void triangulate(const Polygon3& p, double min_area, std::vector<Triangle3>& out) {
  for (int i = 1; i + 1 < p.n; ++i) {
    Triangle3 t{{p.v[0], p.v[i], p.v[i + 1]}, 0.5 * norm(cross(p.v[i] - p.v[0], p.v[i + 1] - p.v[0]))};
    if (t.area > min_area) out.push_back(t);
  }
}

}  // namespace fracfsi::geom
