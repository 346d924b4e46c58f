#include "geom/polygon.hpp"

#include <algorithm>
#include <cmath>

namespace fracfsi::geom {

double signed_area(const Vec2* p, int n) {
  if (n < 3) return 0.0;
  // shoelace relative to p[0] (fewer cancellations than about the origin)
  double a = 0.0;
  for (int i = 1; i + 1 < n; ++i) a += cross(p[i] - p[0], p[i + 1] - p[0]);
  return 0.5 * a;
}

bool is_convex(const Vec2* p, int n) {
  if (n < 3) return false;
  const double a = signed_area(p, n);
  if (!(std::abs(a) > 0.0)) return false;
  const double s = a > 0 ? 1.0 : -1.0;
  for (int i = 0; i < n; ++i) {
    const Vec2 e0 = p[(i + 1) % n] - p[i], e1 = p[(i + 2) % n] - p[(i + 1) % n];
    if (s * cross(e0, e1) < 0.0) return false;
  }
  return true;
}

namespace {

// Remove consecutive (cyclic) vertices closer than tol.
int dedupe(Vec2* v, int n, double tol2) {
  if (n == 0) return 0;
  int m = 1;
  for (int i = 1; i < n; ++i) {
    const Vec2 d = v[i] - v[m - 1];
    if (dot(d, d) > tol2) v[m++] = v[i];
  }
  while (m > 1) {
    const Vec2 d = v[m - 1] - v[0];
    if (dot(d, d) > tol2) break;
    --m;
  }
  return m;
}

}  // namespace

double clip_convex(const Vec2* subject, int ns, const Vec2* clipper, int nc, Polygon2& out) {
  out.n = 0;
  if (ns < 3 || nc < 3 || ns > kMaxClipInput || nc > kMaxClipInput) return 0.0;

  // Work relative to an origin inside the pair's bounding box (better conditioned).
  Vec2 lo = subject[0], hi = subject[0];
  for (int i = 0; i < ns; ++i) {
    lo = {std::min(lo.x, subject[i].x), std::min(lo.y, subject[i].y)};
    hi = {std::max(hi.x, subject[i].x), std::max(hi.y, subject[i].y)};
  }
  Vec2 clo = clipper[0], chi = clipper[0];
  for (int i = 0; i < nc; ++i) {
    clo = {std::min(clo.x, clipper[i].x), std::min(clo.y, clipper[i].y)};
    chi = {std::max(chi.x, clipper[i].x), std::max(chi.y, clipper[i].y)};
  }
  // disjoint bounding boxes: nothing to do
  if (hi.x < clo.x || chi.x < lo.x || hi.y < clo.y || chi.y < lo.y) return 0.0;
  const Vec2 o = 0.5 * (Vec2{std::min(lo.x, clo.x), std::min(lo.y, clo.y)} +
                        Vec2{std::max(hi.x, chi.x), std::max(hi.y, chi.y)});
  // element sizes and the round-off length of the pair
  const double hs = std::max(hi.x - lo.x, hi.y - lo.y), hc = std::max(chi.x - clo.x, chi.y - clo.y);
  if (!(hs > 0.0) || !(hc > 0.0) || !std::isfinite(hs + hc)) return 0.0;
  const double mag = std::max({std::abs(lo.x), std::abs(lo.y), std::abs(hi.x), std::abs(hi.y), std::abs(clo.x),
                               std::abs(clo.y), std::abs(chi.x), std::abs(chi.y), hs, hc});
  const double tol = kRoundTol * mag, tol2 = tol * tol;

  Vec2 c[kMaxClipInput];
  for (int i = 0; i < nc; ++i) c[i] = clipper[i] - o;
  const double ac = signed_area(c, nc);
  if (!(std::abs(ac) > tol * hc)) return 0.0;  // degenerate clipper

  Vec2 bufa[kMaxPolygonVertices], bufb[kMaxPolygonVertices];
  Vec2* a = bufa;
  Vec2* b = bufb;
  int na = ns;
  for (int i = 0; i < ns; ++i) a[i] = subject[i] - o;
  const double as = signed_area(a, na);
  if (!(std::abs(as) > tol * hs)) return 0.0;  // degenerate subject
  if (as < 0) std::reverse(a, a + na);
  na = dedupe(a, na, tol2);

  double s[kMaxPolygonVertices];
  for (int k = 0; k < nc; ++k) {
    // clipper edges in counter-clockwise order; the inside is to the left
    const Vec2 p = ac > 0 ? c[k] : c[(nc - k) % nc];
    const Vec2 q = ac > 0 ? c[(k + 1) % nc] : c[nc - 1 - k];
    const Vec2 e = q - p;
    const double len = norm(e);
    if (!(len > tol)) continue;  // zero-length edge (coincident clipper nodes) clips nothing
    const Vec2 nrm{-e.y / len, e.x / len};
    const double off = dot(nrm, p);
    bool any_out = false, any_in = false;
    for (int i = 0; i < na; ++i) {
      s[i] = dot(nrm, a[i]) - off;
      if (s[i] < 0) any_out = true; else any_in = true;
    }
    if (!any_out) continue;
    if (!any_in) return 0.0;
    int nb = 0;
    for (int i = 0; i < na; ++i) {
      const int j = i + 1 == na ? 0 : i + 1;
      const bool in_i = s[i] >= 0, in_j = s[j] >= 0;
      if (in_i && nb < kMaxPolygonVertices) b[nb++] = a[i];
      if (in_i != in_j && nb < kMaxPolygonVertices) {
        // interpolate from the inside end point: 0 <= t < 1, denominator > 0
        const int u = in_i ? i : j, w = in_i ? j : i;
        const double t = s[u] / (s[u] - s[w]);
        b[nb++] = a[u] + t * (a[w] - a[u]);
      }
    }
    nb = dedupe(b, nb, tol2);
    if (nb < 3) return 0.0;
    std::swap(a, b);
    na = nb;
  }

  const double area = signed_area(a, na);
  if (!(area > tol * std::min(hs, hc))) return 0.0;  // empty, or a round-off sliver of touching cells
  out.n = na;
  for (int i = 0; i < na; ++i) out.v[i] = a[i] + o;
  return area;
}

int convex_pieces(const Vec2* p, int n, Polygon2 pieces[2]) {
  if (n != 3 && n != 4) return 0;
  const double a = signed_area(p, n);
  if (!(std::abs(a) > 0.0)) return 0;
  Vec2 q[4];
  for (int i = 0; i < n; ++i) q[i] = a > 0 ? p[i] : p[n - 1 - i];
  if (n == 3 || is_convex(q, 4)) {
    pieces[0].n = n;
    std::copy(q, q + n, pieces[0].v);
    return 1;
  }
  // non-convex quad: find the reflex vertex r and cut along the diagonal r -- r+2
  int r = -1, nreflex = 0;
  for (int i = 0; i < 4; ++i) {
    const Vec2 e0 = q[i] - q[(i + 3) % 4], e1 = q[(i + 1) % 4] - q[i];
    if (cross(e0, e1) < 0) {
      r = i;
      ++nreflex;
    }
  }
  if (nreflex != 1) return 0;  // self-intersecting (bow-tie)
  const Vec2 t0[3] = {q[r], q[(r + 1) % 4], q[(r + 2) % 4]};
  const Vec2 t1[3] = {q[r], q[(r + 2) % 4], q[(r + 3) % 4]};
  int m = 0;
  for (const Vec2* t : {t0, t1}) {
    if (!(signed_area(t, 3) > 0.0)) continue;
    pieces[m].n = 3;
    std::copy(t, t + 3, pieces[m].v);
    ++m;
  }
  return m;
}

int triangulate(const Polygon2& p, Triangle2* tris) {
  int m = 0;
  for (int i = 1; i + 1 < p.n; ++i) {
    const double a = 0.5 * cross(p.v[i] - p.v[0], p.v[i + 1] - p.v[0]);
    if (!(a > 0.0)) continue;
    tris[m].v[0] = p.v[0];
    tris[m].v[1] = p.v[i];
    tris[m].v[2] = p.v[i + 1];
    tris[m].area = a;
    ++m;
  }
  return m;
}

}  // namespace fracfsi::geom
