#include "solidgeo/benchmark.hpp"

#include <cmath>
#include <string>

#include "base/error.hpp"

namespace fracfsi::solid {

namespace {

constexpr double kPi = 3.14159265358979323846;

P2 add(P2 a, P2 b, double s = 1) { return {a[0] + s * b[0], a[1] + s * b[1]}; }

// Point of the line p + t d at x = 0.
P2 at_x0(P2 p, P2 d) { return add(p, d, -p[0] / d[0]); }

// Intersection of lines p + s d and q + t e.
P2 intersect(P2 p, P2 d, P2 q, P2 e) {
  const double det = d[0] * (-e[1]) - d[1] * (-e[0]);
  const double s = ((q[0] - p[0]) * (-e[1]) - (q[1] - p[1]) * (-e[0])) / det;
  return add(p, d, s);
}

std::string mm(double x) { return std::to_string(x * 1e3) + " mm"; }

}  // namespace

double BenchmarkLayout::box_area() const {
  double xa = 1e300, xb = -1e300, ya = 1e300, yb = -1e300;
  for (const auto& b : bodies)
    for (const auto& v : b.v) xa = std::min(xa, v[0]), xb = std::max(xb, v[0]), ya = std::min(ya, v[1]), yb = std::max(yb, v[1]);
  return (xb - xa) * (yb - ya);
}

BenchmarkLayout benchmark_layout(const BenchmarkParams& p) {
  const double L = p.length, H = p.height, a = p.aperture, xi = p.x_intersection;
  if (!(L > 0) || !(H > 0) || (p.dim == 3 && !(p.width > 0))) throw UsageError("option '--size': lengths must be positive");
  if (!(a > 0) || a > 0.5 * H) throw UsageError("option '--aperture': must lie in (0, height/2]");
  if (!(p.angle_upper > 1 && p.angle_upper < 80) || !(p.angle_lower > 1 && p.angle_lower < 80))
    throw UsageError("option '--branch-angles': angles must lie in (1, 80) degrees");
  const double tu = p.angle_upper * kPi / 180, tl = p.angle_lower * kPi / 180;
  const double yc = 0.5 * H;
  const P2 J{xi, yc};
  // Branch directions (pointing left, away from the junction) and their outer normals.
  const P2 du{-std::cos(tu), std::sin(tu)}, nu{std::sin(tu), std::cos(tu)};
  const P2 dl{-std::cos(tl), -std::sin(tl)}, nl{std::sin(tl), -std::cos(tl)};
  // Corners of the plates where a branch's outer wall meets the main channel's wall.
  const P2 Pu{xi + 0.5 * a * std::tan(0.5 * tu), yc + 0.5 * a}, Pl{xi + 0.5 * a * std::tan(0.5 * tl), yc - 0.5 * a};
  const P2 A1 = at_x0(add(J, nu, 0.5 * a), du);   // upper branch, outer wall at x = 0
  const P2 A2 = at_x0(add(J, nu, -0.5 * a), du);  // upper branch, inner wall (wedge) at x = 0
  const P2 B1 = at_x0(add(J, nl, 0.5 * a), dl);   // lower branch, outer wall
  const P2 B2 = at_x0(add(J, nl, -0.5 * a), dl);  // lower branch, inner wall
  const P2 W = intersect(add(J, nu, -0.5 * a), du, add(J, nl, -0.5 * a), dl);  // wedge tip
  const double t_min = 0.5 * a;  // thinnest plate allowed at x = 0
  if (!(xi > 0 && Pu[0] < L && Pl[0] < L))
    throw UsageError("option '--intersection-x': must lie inside the box, got " + mm(xi));
  if (!(W[0] > 0)) throw UsageError("option '--intersection-x': too small for the channels to separate at x = 0");
  if (A1[1] > H - t_min)
    throw UsageError("the upper branch leaves the box at x = 0 (outer wall at " + mm(A1[1]) + " of " + mm(H) +
                     "): reduce '--branch-angles' or '--intersection-x'");
  if (B1[1] < t_min)
    throw UsageError("the lower branch leaves the box at x = 0 (outer wall at " + mm(B1[1]) +
                     "): reduce '--branch-angles' or '--intersection-x'");
  BenchmarkLayout lay;
  const P2 MUr{L, yc + 0.5 * a}, MLr{L, yc - 0.5 * a};
  // Counter-clockwise bodies; names per edge.
  lay.bodies.push_back({"upper_plate",
                        {A1, Pu, MUr, {L, H}, {0, H}},
                        {{"upper_plate_fracture"}, {"upper_plate_fracture"}, {"right"}, {"top"}, {"left"}}});
  lay.bodies.push_back({"wedge", {B2, W, A2}, {{"wedge_lower_fracture"}, {"wedge_upper_fracture"}, {"left"}}});
  lay.bodies.push_back({"lower_plate",
                        {{0, 0}, {L, 0}, MLr, Pl, B1},
                        {{"bottom"}, {"right"}, {"lower_plate_fracture"}, {"lower_plate_fracture"}, {"left"}}});
  lay.fluid = {"fluid",
               {B1, Pl, MLr, MUr, Pu, A1, A2, W, B2},
               {{"walls"}, {"walls"}, {"outlet"}, {"walls"}, {"walls"}, {"inlet"}, {"walls"}, {"walls"}, {"inlet"}}};
  return lay;
}

}  // namespace fracfsi::solid
