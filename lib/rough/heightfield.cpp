#include "rough/heightfield.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "base/error.hpp"

#ifdef FRACFSI_HAVE_CGAL
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#endif

namespace fracfsi::rough {

double Heightfield::sample(double x, double y) const {
  const double tx = 1e-9 * std::max(1.0, std::fabs(x1() - x0)), ty = 1e-9 * std::max(1.0, std::fabs(y1() - y0));
  if (x < x0 - tx * dx || x > x1() + tx * dx || y < y0 - ty * dy || y > y1() + ty * dy)
    throw InputError(source + ": surface does not cover (" + std::to_string(x) + ", " + std::to_string(y) +
                     ") m; it spans x in [" + std::to_string(x0) + ", " + std::to_string(x1()) + "], y in [" +
                     std::to_string(y0) + ", " + std::to_string(y1()) + "]");
  double fx = (x - x0) / dx, fy = (y - y0) / dy;
  // Snap to nodes so that node samples are exact.
  if (std::fabs(fx - std::round(fx)) < 1e-9) fx = std::round(fx);
  if (std::fabs(fy - std::round(fy)) < 1e-9) fy = std::round(fy);
  fx = std::clamp(fx, 0.0, double(nx - 1));
  fy = std::clamp(fy, 0.0, double(ny - 1));
  int i = std::min(int(std::floor(fx)), nx - 2), j = std::min(int(std::floor(fy)), ny - 2);
  const double s = fx - i, t = fy - j;
  if (s == 0 && t == 0) return at(i, j);
  const double z00 = at(i, j), z10 = at(i + 1, j), z11 = at(i + 1, j + 1), z01 = at(i, j + 1);
  if (s >= t) return z00 + s * (z10 - z00) + t * (z11 - z10);
  return z00 + t * (z01 - z00) + s * (z11 - z01);
}

bool Heightfield::covers(double xa, double ya, double xb, double yb) const {
  const double tx = 1e-9 * std::max(1.0, std::fabs(x1() - x0)) * dx, ty = 1e-9 * std::max(1.0, std::fabs(y1() - y0)) * dy;
  return xa >= x0 - tx && xb <= x1() + tx && ya >= y0 - ty && yb <= y1() + ty;
}

namespace {

// Sorted distinct values, merging values closer than tol.
std::vector<double> distinct(std::vector<double> v, double tol) {
  std::sort(v.begin(), v.end());
  std::vector<double> out;
  for (double x : v)
    if (out.empty() || x - out.back() > tol) out.push_back(x);
  return out;
}

bool uniform(const std::vector<double>& v, double& step) {
  if (v.size() < 2) return false;
  step = (v.back() - v.front()) / double(v.size() - 1);
  for (std::size_t k = 0; k < v.size(); ++k)
    if (std::fabs(v[k] - (v.front() + k * step)) > 1e-6 * step) return false;
  return step > 0;
}

// Rasterises triangles onto a grid over their bounding box with spacing h; nodes that no triangle
// covers take the value of the nearest covered node (breadth-first over the grid).
Heightfield rasterise(const std::vector<std::array<double, 3>>& p, const std::vector<std::array<long, 3>>& tris,
                      double h, const std::string& source) {
  double xa = std::numeric_limits<double>::max(), ya = xa, xb = -xa, yb = -xa;
  for (const auto& q : p) xa = std::min(xa, q[0]), xb = std::max(xb, q[0]), ya = std::min(ya, q[1]), yb = std::max(yb, q[1]);
  if (!(xb > xa) || !(yb > ya) || !(h > 0)) throw InputError(source + ": surface has no extent in x or y");
  Heightfield g;
  g.source = source;
  g.nx = std::max(2, int(std::lround((xb - xa) / h)) + 1);
  g.ny = std::max(2, int(std::lround((yb - ya) / h)) + 1);
  if (double(g.nx) * g.ny > 5e7) throw InputError(source + ": surface too finely sampled for a heightfield grid");
  g.x0 = xa, g.y0 = ya, g.dx = (xb - xa) / (g.nx - 1), g.dy = (yb - ya) / (g.ny - 1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  g.z.assign(std::size_t(g.nx) * g.ny, nan);
  const double ztol = 1e-9 * std::max(xb - xa, yb - ya);
  for (const auto& t : tris) {
    const auto &a = p[t[0]], &b = p[t[1]], &c = p[t[2]];
    const double det = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
    if (std::fabs(det) < 1e-300) continue;  // vertical or degenerate: no area in projection
    const double lo_x = std::min({a[0], b[0], c[0]}), hi_x = std::max({a[0], b[0], c[0]});
    const double lo_y = std::min({a[1], b[1], c[1]}), hi_y = std::max({a[1], b[1], c[1]});
    const int i0 = std::max(0, int(std::ceil((lo_x - g.x0) / g.dx - 1e-9))), i1 = std::min(g.nx - 1, int(std::floor((hi_x - g.x0) / g.dx + 1e-9)));
    const int j0 = std::max(0, int(std::ceil((lo_y - g.y0) / g.dy - 1e-9))), j1 = std::min(g.ny - 1, int(std::floor((hi_y - g.y0) / g.dy + 1e-9)));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const double x = g.x(i), y = g.y(j);
        const double l1 = ((b[0] - x) * (c[1] - y) - (c[0] - x) * (b[1] - y)) / det;
        const double l2 = ((c[0] - x) * (a[1] - y) - (a[0] - x) * (c[1] - y)) / det;
        const double l3 = 1.0 - l1 - l2;
        const double eps = -1e-10;
        if (l1 >= eps && l2 >= eps && l3 >= eps) {
          double& z = g.z[i + std::size_t(g.nx) * j];
          const double zt = l1 * a[2] + l2 * b[2] + l3 * c[2];
          if (std::isnan(z)) z = zt;
          else if (std::fabs(z - zt) > ztol)
            throw InputError(source + ": not a surface over (x, y): two triangles above (" + std::to_string(x) + ", " +
                             std::to_string(y) + ") at z = " + std::to_string(z) + " and " + std::to_string(zt) +
                             " (overhang or closed surface)");
        }
      }
  }
  std::deque<std::size_t> queue;
  std::size_t missing = 0;
  for (std::size_t k = 0; k < g.z.size(); ++k) {
    if (!std::isnan(g.z[k])) queue.push_back(k);
    else ++missing;
  }
  if (queue.empty()) throw InputError(source + ": no triangle covers any grid node (is it a surface over x, y?)");
  while (!queue.empty()) {
    const std::size_t k = queue.front();
    queue.pop_front();
    const int i = int(k % g.nx), j = int(k / g.nx);
    const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
    for (int d = 0; d < 4; ++d) {
      const int a = i + di[d], b = j + dj[d];
      if (a < 0 || b < 0 || a >= g.nx || b >= g.ny) continue;
      double& z = g.z[a + std::size_t(g.nx) * b];
      if (std::isnan(z)) z = g.z[k], queue.push_back(a + std::size_t(g.nx) * b);
    }
  }
  g.note = "sampled on a " + std::to_string(g.nx) + "x" + std::to_string(g.ny) + " grid (spacing " +
           std::to_string(g.dx) + " m x " + std::to_string(g.dy) + " m)";
  if (missing) g.note += ", " + std::to_string(missing) + " nodes outside the surface set to the nearest value";
  return g;
}

}  // namespace

Heightfield heightfield_from_points(const std::vector<std::array<double, 3>>& pts, const std::string& source) {
  if (pts.size() < 4) throw InputError(source + ": need at least 4 points for a surface, found " + std::to_string(pts.size()));
  for (const auto& q : pts)
    if (!std::isfinite(q[0]) || !std::isfinite(q[1]) || !std::isfinite(q[2])) throw InputError(source + ": non-finite coordinate");
  double xa = pts[0][0], xb = xa, ya = pts[0][1], yb = ya;
  for (const auto& q : pts) xa = std::min(xa, q[0]), xb = std::max(xb, q[0]), ya = std::min(ya, q[1]), yb = std::max(yb, q[1]);
  const double ext = std::max(xb - xa, yb - ya);
  if (!(ext > 0)) throw InputError(source + ": all points coincide in x, y");
  std::vector<double> xs, ys;
  for (const auto& q : pts) xs.push_back(q[0]), ys.push_back(q[1]);
  // 1. A complete regular grid in any order?
  const std::vector<double> ux = distinct(xs, 1e-9 * ext), uy = distinct(ys, 1e-9 * ext);
  double sx = 0, sy = 0;
  if (ux.size() * uy.size() == pts.size() && uniform(ux, sx) && uniform(uy, sy)) {
    Heightfield g;
    g.source = source;
    g.nx = int(ux.size()), g.ny = int(uy.size());
    g.x0 = ux.front(), g.y0 = uy.front(), g.dx = sx, g.dy = sy;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    g.z.assign(pts.size(), nan);
    bool complete = true;
    for (const auto& q : pts) {
      const long i = std::lround((q[0] - g.x0) / sx), j = std::lround((q[1] - g.y0) / sy);
      double& z = g.z[i + std::size_t(g.nx) * j];
      if (!std::isnan(z)) complete = false;
      z = q[2];
    }
    if (complete) return g;
  }
  // 2. Scattered: Delaunay triangulation in x, y, sampled at the mean point spacing.
#ifdef FRACFSI_HAVE_CGAL
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Vb = CGAL::Triangulation_vertex_base_with_info_2<long, K>;
  using Tds = CGAL::Triangulation_data_structure_2<Vb>;
  using DT = CGAL::Delaunay_triangulation_2<K, Tds>;
  std::vector<std::pair<K::Point_2, long>> in;
  in.reserve(pts.size());
  for (std::size_t k = 0; k < pts.size(); ++k) in.emplace_back(K::Point_2(pts[k][0], pts[k][1]), long(k));
  DT dt(in.begin(), in.end());
  std::vector<std::array<long, 3>> tris;
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f)
    tris.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  const double h = std::sqrt((xb - xa) * (yb - ya) / double(pts.size()));
  Heightfield g = rasterise(pts, tris, h, source);
  g.note = "scattered points, Delaunay-interpolated and " + g.note;
  return g;
#else
  throw InputError(source + ": points do not form a regular grid, and scattered points need CGAL (not found at build time)");
#endif
}

Heightfield heightfield_from_triangles(const std::vector<std::array<double, 3>>& pts,
                                       const std::vector<std::array<long, 3>>& tris, const std::string& source) {
  if (tris.empty()) throw InputError(source + ": no triangles");
  std::vector<double> len;
  for (const auto& t : tris)
    for (int e = 0; e < 3; ++e) {
      if (t[e] < 0 || std::size_t(t[e]) >= pts.size()) throw InputError(source + ": triangle vertex index out of range");
      const auto &a = pts[t[e]], &b = pts[t[(e + 1) % 3]];
      const double l = std::hypot(b[0] - a[0], b[1] - a[1]);
      if (l > 0) len.push_back(l);
    }
  for (const auto& q : pts)
    if (!std::isfinite(q[0]) || !std::isfinite(q[1]) || !std::isfinite(q[2])) throw InputError(source + ": non-finite coordinate");
  if (len.empty()) throw InputError(source + ": triangles have no extent in x, y");
  std::nth_element(len.begin(), len.begin() + len.size() / 2, len.end());
  Heightfield g = rasterise(pts, tris, len[len.size() / 2], source);
  g.note = "triangulated surface " + g.note;
  return g;
}

}  // namespace fracfsi::rough
