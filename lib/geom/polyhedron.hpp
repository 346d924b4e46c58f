// Convex polyhedron clipping in 3D, allocation-free.
//
// Representation and algorithm follow r3d (D. Powell & T. Abel, "An exact general remeshing scheme
// applied to physically conservative voxelization", J. Comput. Phys. 297, 2015): a convex
// polyhedron whose vertices all have degree three is stored as vertex positions plus, per vertex,
// its three neighbours in a fixed rotational order.  Clipping by a half-space
//   * classifies vertices by the sign of the signed distance (no tolerance; 0 = inside),
//   * inserts one vertex on every edge joining an inside and an outside vertex (interpolated from
//     the inside end, so the weight lies in [0, 1) and is never NaN),
//   * links the new vertices into the cap face by walking the old faces, and
//   * compacts the vertex list.
// All decisions are combinatorial, so the output is a consistent closed polyhedron even when
// vertices lie on (or within round-off of) the plane; such cases only create zero-length edges or
// zero-volume slivers, which tetrahedralize() drops.  New vertices keep degree three, so tets and
// hexahedra stay in the class after any number of clips.
//
// Rotation convention: walking a face arrives at vertex `cur` from `prev`; the next vertex is
// nbr[cur][(index of prev in nbr[cur] + 1) % 3].  With the initial tables below, every face is then
// traversed counter-clockwise seen from outside, so the fan tet (apex, f0, f_i, f_i+1) with an
// apex inside the polyhedron has positive volume.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "geom/vec.hpp"

namespace fracfsi::geom {

// A tet (4 planes) clipped by a hexahedron (6 planes), or a hex by a hex, stays far below this
// (a convex polyhedron with F faces and degree-3 vertices has 2F - 4 vertices; round-off can only
// add zero-length edges).  Overflow throws std::length_error (never observed).
constexpr int kMaxPolyhedronVertices = 64;

// Half-space {x : dot(n, x) + d >= 0}; n is a unit vector, so the value is a signed distance.
struct Plane {
  Vec3 n;
  double d = 0;
};
inline double signed_distance(const Plane& p, Vec3 x) { return dot(p.n, x) + p.d; }

// Plane through a point with a (not necessarily unit) inward normal; zero normal -> n = 0.
Plane plane_from_normal(Vec3 inward_normal, Vec3 point);

// A tetrahedron of a decomposition; `w` is its (signed) measure used as quadrature weight:
// the volume of the tet times the sign of the convex pieces it came from (see cell_intersect.hpp).
struct Tet {
  Vec3 v[4];
  double w;
};

class Polyhedron {
 public:
  // Tetrahedron with vertices in any orientation.
  void init_tet(const Vec3 v[4]);
  // Convex hexahedron with planar faces, nodes in gmsh/VTK order, positively oriented
  // (node 0..7 = (0,0,0),(1,0,0),(1,1,0),(0,1,0),(0,0,1),(1,0,1),(1,1,1),(0,1,1) of the cube).
  void init_hex(const Vec3 v[8]);

  // Keep the part on the inside of the plane.  Returns false if nothing is left.
  bool clip(const Plane& p);
  bool clip(const Plane* planes, int n) {
    for (int i = 0; i < n; ++i)
      if (!clip(planes[i])) return false;
    return true;
  }

  int num_vertices() const { return nv_; }
  bool empty() const { return nv_ < 4; }
  Vec3 vertex(int i) const { return pos_[i]; }
  int neighbor(int i, int k) const { return nbr_[i][k]; }

  // Volume by the fan decomposition below (sum of all fan tets, none dropped).
  double volume() const;
  // Number of faces (each walked once); for tests.
  int num_faces() const;

  // Decompose into tets: apex = vertex 0, fanned over every face not containing it, each face
  // fanned from its first vertex.  Tets with volume <= min_volume are skipped; the others are
  // appended to `out` with weight sign * volume.  Returns the sum of the appended weights.
  double tetrahedralize(std::vector<Tet>& out, double sign = 1.0, double min_volume = 0.0) const;

  // Visit every fan tet (a, b, c, d, volume) including degenerate ones; returns the count.
  template <class F>
  int for_each_tet(F&& f) const;

 private:
  void finish_init(int nv, const Vec3* v, const std::uint8_t (*nbr)[3]);

  int nv_ = 0;
  Vec3 pos_[kMaxPolyhedronVertices];
  std::uint8_t nbr_[kMaxPolyhedronVertices][3];
};

template <class F>
int Polyhedron::for_each_tet(F&& f) const {
  if (nv_ < 4) return 0;
  const Vec3 apex = pos_[0];
  if (nv_ == 4) {  // still a tetrahedron (K4): its only fan tet is the face opposite vertex 0
    int a = nbr_[0][0], b = nbr_[0][2], c = nbr_[0][1];
    const double d = det3(apex, pos_[a], pos_[b], pos_[c]);
    if (d < 0) std::swap(b, c);
    f(apex, pos_[a], pos_[b], pos_[c], (d < 0 ? -d : d) * (1.0 / 6.0));
    return 1;
  }
  std::uint8_t mark[kMaxPolyhedronVertices][3];
  for (int v = 0; v < nv_; ++v) mark[v][0] = mark[v][1] = mark[v][2] = 0;
  int face[kMaxPolyhedronVertices];
  int count = 0;
  for (int v = 0; v < nv_; ++v)
    for (int k = 0; k < 3; ++k) {
      if (mark[v][k]) continue;
      // walk the face that contains the directed edge v -> nbr[v][k]
      int m = 0, a = v, ka = k;
      bool has_apex = false;
      do {
        mark[a][ka] = 1;
        face[m++] = a;
        has_apex |= (a == 0);
        const int b = nbr_[a][ka];
        const int ib = nbr_[b][0] == a ? 0 : (nbr_[b][1] == a ? 1 : 2);
        ka = ib == 2 ? 0 : ib + 1;
        a = b;
      } while (a != v && m < nv_);
      if (has_apex) continue;
      const Vec3 f0 = pos_[face[0]];
      for (int i = 1; i + 1 < m; ++i) {
        const Vec3 fi = pos_[face[i]], fj = pos_[face[i + 1]];
        f(apex, f0, fi, fj, det3(apex, f0, fi, fj) * (1.0 / 6.0));
        ++count;
      }
    }
  return count;
}

}  // namespace fracfsi::geom
