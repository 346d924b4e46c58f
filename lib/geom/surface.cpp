#include "geom/surface.hpp"

#include <algorithm>
#include <cmath>

namespace fracfsi::geom {

PlaneFrame plane_frame(Vec3 origin, Vec3 normal) {
  PlaneFrame f;
  f.o = origin;
  const double len = norm(normal);
  if (!(len > 0.0)) return f;
  f.n = (1.0 / len) * normal;
  // e1: the coordinate axis least aligned with n, made orthogonal to it
  const double ax = std::abs(f.n.x), ay = std::abs(f.n.y), az = std::abs(f.n.z);
  const Vec3 t = (ax <= ay && ax <= az) ? Vec3{1, 0, 0} : (ay <= az ? Vec3{0, 1, 0} : Vec3{0, 0, 1});
  const Vec3 e = t - dot(t, f.n) * f.n;
  f.e1 = (1.0 / norm(e)) * e;
  f.e2 = cross(f.n, f.e1);
  return f;
}

PlaneFrame plane_frame(const Vec3* p, int n) {
  PlaneFrame f;
  if (n < 3) return f;
  Vec3 nrm{0, 0, 0}, c{0, 0, 0};
  for (int i = 0; i < n; ++i) {
    const Vec3 a = p[i], b = p[(i + 1) % n];
    nrm = nrm + Vec3{(a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y)};
    c = c + a;
  }
  c = (1.0 / n) * c;
  f.o = c;
  const double len = norm(nrm);
  if (!(len > 0.0)) return f;
  f.n = (1.0 / len) * nrm;
  int best = 0;
  double lmax = -1.0;
  for (int i = 0; i < n; ++i) {
    const Vec3 e = p[(i + 1) % n] - p[i];
    const double l = dot(e, e);
    if (l > lmax) {
      lmax = l;
      best = i;
    }
  }
  Vec3 e = p[(best + 1) % n] - p[best];
  e = e - dot(e, f.n) * f.n;
  const double le = norm(e);
  if (!(le > 0.0)) return plane_frame(c, nrm);
  f.e1 = (1.0 / le) * e;
  f.e2 = cross(f.n, f.e1);
  return f;
}

double intersect_coplanar(const Vec3* a, int na, const Vec3* b, int nb, const PlaneFrame& frame,
                          Polygon3* out, std::vector<Triangle3>* tris) {
  if (out) out->n = 0;
  if (na < 3 || nb < 3 || na > 4 || nb > 4 || !(dot(frame.n, frame.n) > 0.5)) return 0.0;
  Vec2 la[4], lb[4];
  for (int i = 0; i < na; ++i) la[i] = frame.to_local(a[i]);
  for (int i = 0; i < nb; ++i) lb[i] = frame.to_local(b[i]);
  Polygon2 pa[2], pb[2], r;
  const int ma = convex_pieces(la, na, pa), mb = convex_pieces(lb, nb, pb);
  double sum = 0.0;
  Triangle2 t[kMaxPolygonVertices];
  for (int i = 0; i < ma; ++i)
    for (int j = 0; j < mb; ++j) {
      if (!(clip_convex(pa[i].v, pa[i].n, pb[j].v, pb[j].n, r) > 0.0)) continue;
      if (out && ma == 1 && mb == 1) {
        out->n = r.n;
        for (int k = 0; k < r.n; ++k) out->v[k] = frame.to_global(r.v[k]);
      }
      const int nt = triangulate(r, t);
      for (int k = 0; k < nt; ++k) {
        sum += t[k].area;
        if (tris)
          tris->push_back(Triangle3{{frame.to_global(t[k].v[0]), frame.to_global(t[k].v[1]),
                                     frame.to_global(t[k].v[2])},
                                    t[k].area});
      }
    }
  return sum;
}

double intersect_coplanar(const Vec3* a, int na, const Vec3* b, int nb, Polygon3* out,
                          std::vector<Triangle3>* tris) {
  return intersect_coplanar(a, na, b, nb, plane_frame(a, na), out, tris);
}

double segment_overlap(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1, Segment2* out) {
  if (out) *out = Segment2{a0, a0};
  const Vec2 d = a1 - a0;
  const double L = norm(d);
  if (!(L > 0.0)) return 0.0;
  const Vec2 u = (1.0 / L) * d;
  double t0 = dot(b0 - a0, u), t1 = dot(b1 - a0, u);
  if (t0 > t1) std::swap(t0, t1);
  const double lo = std::max(0.0, t0), hi = std::min(L, t1);
  if (!(hi > lo)) return 0.0;
  if (out) *out = Segment2{a0 + lo * u, a0 + hi * u};
  return hi - lo;
}

void append_quadrature(const Segment2& s, int order, std::vector<QuadPoint>& out) {
  const SimplexRule& r = line_rule(order);
  const double L = s.length();
  for (int i = 0; i < r.size(); ++i) {
    const Vec2 x = r.bary[2 * i] * s.a + r.bary[2 * i + 1] * s.b;
    out.push_back({{x.x, x.y, 0.0}, r.w[i] * L});
  }
}

}  // namespace fracfsi::geom
