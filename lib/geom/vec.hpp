// Small POD vectors and boxes for the geometry kernels of lib/geom.
// Plain structs (no Eigen) so that the hot clipping loops stay trivially copyable, alignment-free
// and easy for the compiler to keep in registers.
#pragma once

#include <algorithm>
#include <cfloat>
#include <cmath>

namespace fracfsi::geom {

// Round-off tolerance of all kernels, relative to the magnitude of the coordinates (see
// docs/transfer-geometry.md): a point is only ever *moved* (merged) or a piece *dropped* when the
// change is below what rounding the input coordinates already implies.
constexpr double kRoundTol = 4 * DBL_EPSILON;

struct Vec2 {
  double x = 0, y = 0;
};

struct Vec3 {
  double x = 0, y = 0, z = 0;
};

inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double norm(Vec2 a) { return std::sqrt(dot(a, a)); }

inline Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator*(double s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(Vec3 a) { return std::sqrt(dot(a, a)); }
// det[b-a, c-a, d-a] = 6 * signed volume of the tetrahedron (a, b, c, d).
inline double det3(Vec3 a, Vec3 b, Vec3 c, Vec3 d) { return dot(b - a, cross(c - a, d - a)); }

// Axis-aligned bounding box (2D boxes have lo.z = hi.z = 0).
// (Not an aggregate on purpose: box.add({x, y, z}) must pick add(Vec3).)
struct Aabb {
  Vec3 lo{1e300, 1e300, 1e300};
  Vec3 hi{-1e300, -1e300, -1e300};

  Aabb() {}  // empty box
  Aabb(Vec3 lo_, Vec3 hi_) : lo(lo_), hi(hi_) {}

  void add(Vec3 p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  void add(const Aabb& b) {
    add(b.lo);
    add(b.hi);
  }
  bool empty() const { return lo.x > hi.x; }
  Vec3 extent() const { return hi - lo; }
  // Largest coordinate magnitude (the scale of the coordinates' round-off).
  double magnitude() const {
    return empty() ? 0.0
                   : std::max({std::abs(lo.x), std::abs(lo.y), std::abs(lo.z), std::abs(hi.x), std::abs(hi.y),
                               std::abs(hi.z)});
  }
  double diameter() const { return empty() ? 0.0 : norm(hi - lo); }
  // Grow by `abs` plus `rel` times the diameter on every side.
  Aabb padded(double rel, double abs = 0.0) const {
    const double p = abs + rel * diameter();
    Aabb b = *this;
    b.lo = lo - Vec3{p, p, p};
    b.hi = hi + Vec3{p, p, p};
    return b;
  }
};

// Closed-box overlap test (touching boxes overlap).
inline bool overlaps(const Aabb& a, const Aabb& b) {
  return a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y &&
         a.lo.z <= b.hi.z && b.lo.z <= a.hi.z;
}

}  // namespace fracfsi::geom
