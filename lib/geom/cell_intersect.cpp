#include "geom/cell_intersect.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fracfsi::geom {

namespace {

// gmsh/VTK hexahedron faces, counter-clockwise seen from outside (as in polyhedron.cpp).
constexpr int kHexFaces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                 {3, 7, 6, 2}, {0, 4, 7, 3}, {1, 2, 6, 5}};
// Positively oriented tet: faces counter-clockwise from outside.
constexpr int kTetFaces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};

Aabb box_of(const Vec3* v, int n) {
  Aabb b;
  for (int i = 0; i < n; ++i) b.add(v[i]);
  return b;
}

// Tet piece from 4 points in any orientation; returns false (piece unusable) if degenerate.
// With keep_sign, p.sign records the orientation of the input (+1 / -1; sub-tets of a hex),
// otherwise it is +1 (a mesh tet given in mirrored order is the same point set).
bool make_tet_piece(const Vec3 in[4], ConvexPiece3& p, double min_volume, bool keep_sign) {
  const double d = det3(in[0], in[1], in[2], in[3]) / 6.0;
  if (!(std::abs(d) > min_volume)) return false;
  p.nv = 4;
  p.np = 4;
  p.v[0] = in[0];
  p.v[1] = d > 0 ? in[1] : in[2];
  p.v[2] = d > 0 ? in[2] : in[1];
  p.v[3] = in[3];
  if (d < 0) std::swap(p.vid[1], p.vid[2]);
  for (int f = 0; f < 4; ++f) {
    const Vec3 a = p.v[kTetFaces[f][0]], b = p.v[kTetFaces[f][1]], c = p.v[kTetFaces[f][2]];
    p.pl[f] = plane_from_normal(cross(c - a, b - a), (1.0 / 3.0) * (a + b + c));
  }
  p.box = box_of(p.v, 4);
  p.volume = std::abs(d);
  p.sign = (keep_sign && d < 0) ? -1.0 : 1.0;
  return true;
}

// Signed volume of the 24-tet star (cell centroid, edge, face centroid) of a hexahedron.
double star_volume(const Vec3 v[8]) {
  Vec3 c{0, 0, 0};
  for (int i = 0; i < 8; ++i) c = c + v[i];
  c = 0.125 * c;
  double vol = 0.0;
  for (const auto& f : kHexFaces) {
    const Vec3 m = 0.25 * (v[f[0]] + v[f[1]] + v[f[2]] + v[f[3]]);
    for (int i = 0; i < 4; ++i) vol += det3(c, v[f[i]], v[f[(i + 1) % 4]], m);
  }
  return vol / 6.0;
}

}  // namespace

// ---- 2D ------------------------------------------------------------------------------------------

void make_pieces_2d(const Vec2* nodes, int n, CellPieces2& out) {
  out = CellPieces2{};
  Polygon2 pieces[2];
  const int m = convex_pieces(nodes, n, pieces);
  for (int i = 0; i < m; ++i) {
    ConvexPiece2& p = out.p[out.n++];
    p.poly = pieces[i];
    p.area = area(pieces[i]);
    p.box = Aabb{};
    for (int k = 0; k < pieces[i].n; ++k) p.box.add(Vec3{pieces[i].v[k].x, pieces[i].v[k].y, 0.0});
    out.box.add(p.box);
    out.area += p.area;
  }
}

double intersect(const CellPieces2& a, const CellPieces2& b, std::vector<Triangle2>* tris) {
  if (a.n == 0 || b.n == 0 || !overlaps(a.box, b.box)) return 0.0;
  double sum = 0.0;
  Polygon2 r;
  Triangle2 t[kMaxPolygonVertices];
  for (int i = 0; i < a.n; ++i)
    for (int j = 0; j < b.n; ++j) {
      const ConvexPiece2 &pa = a.p[i], &pb = b.p[j];
      if (!overlaps(pa.box, pb.box)) continue;
      if (!(clip_convex(pa.poly.v, pa.poly.n, pb.poly.v, pb.poly.n, r) > 0.0)) continue;
      const int nt = triangulate(r, t);  // only triangles of positive area
      for (int k = 0; k < nt; ++k) {
        sum += t[k].area;
        if (tris) tris->push_back(t[k]);
      }
    }
  return sum;
}

// ---- 3D ------------------------------------------------------------------------------------------

void make_pieces_tet(const Vec3 v[4], CellPieces3& out) {
  out.n = 0;
  out.npts = 0;
  out.split = false;
  out.volume = 0.0;
  out.box = box_of(v, 4);
  const double h = out.box.diameter();
  if (make_tet_piece(v, out.p[0], kRoundTol * std::max(out.box.magnitude(), h) * h * h, false)) {
    out.n = 1;
    out.volume = out.p[0].volume;
  }
}

void make_pieces_hex(const Vec3 vin[8], CellPieces3& out, HexMode mode) {
  out.n = 0;
  out.npts = 0;
  out.split = false;
  out.volume = 0.0;
  out.box = box_of(vin, 8);
  const double h = out.box.diameter();
  if (!(h > 0.0) || !std::isfinite(h)) return;

  Vec3 v[8];
  std::copy(vin, vin + 8, v);
  double vol = star_volume(v);
  if (vol < 0) {  // mirrored node order: reflect the reference numbering (swap 1<->3, 5<->7)
    std::swap(v[1], v[3]);
    std::swap(v[5], v[7]);
    vol = -vol;
  }
  // round-off volume of the cell: a flat cell, or a flat sub-tet, is dropped
  const double min_volume = kRoundTol * std::max(out.box.magnitude(), h) * h * h;
  if (!(vol > min_volume)) return;  // degenerate cell

  if (mode == HexMode::Auto) {
    ConvexPiece3& p = out.p[0];
    const double tol = kPlanarTol * h + 16 * kRoundTol * out.box.magnitude();
    bool ok = true;
    for (int f = 0; f < 6 && ok; ++f) {
      const Vec3 q0 = v[kHexFaces[f][0]], q1 = v[kHexFaces[f][1]], q2 = v[kHexFaces[f][2]],
                 q3 = v[kHexFaces[f][3]];
      // inward normal from the diagonals, through the face centroid
      p.pl[f] = plane_from_normal(cross(q3 - q1, q2 - q0), 0.25 * (q0 + q1 + q2 + q3));
      if (!(dot(p.pl[f].n, p.pl[f].n) > 0.5)) ok = false;
      for (int k = 0; k < 4 && ok; ++k)
        if (std::abs(signed_distance(p.pl[f], v[kHexFaces[f][k]])) > tol) ok = false;  // warped
      for (int k = 0; k < 8 && ok; ++k)
        if (signed_distance(p.pl[f], v[k]) < -tol) ok = false;  // not convex
    }
    if (ok) {
      p.nv = 8;
      p.np = 6;
      std::copy(v, v + 8, p.v);
      p.box = out.box;
      p.volume = vol;
      p.sign = 1.0;
      out.n = 1;
      out.volume = vol;
      return;
    }
  }

  // 24-tet star decomposition over the shared points: 0 = centroid, 1..8 = nodes, 9..14 = faces
  out.split = true;
  Vec3 c{0, 0, 0};
  for (int i = 0; i < 8; ++i) c = c + v[i];
  c = 0.125 * c;
  out.npts = 15;
  out.pts[0] = c;
  for (int i = 0; i < 8; ++i) out.pts[1 + i] = v[i];
  for (int fi = 0; fi < 6; ++fi) {
    const auto& f = kHexFaces[fi];
    const Vec3 m = 0.25 * (v[f[0]] + v[f[1]] + v[f[2]] + v[f[3]]);
    out.pts[9 + fi] = m;
    for (int i = 0; i < 4; ++i) {
      const Vec3 t[4] = {c, v[f[i]], v[f[(i + 1) % 4]], m};
      ConvexPiece3& p = out.p[out.n];
      p.vid[0] = 0;
      p.vid[1] = std::uint8_t(1 + f[i]);
      p.vid[2] = std::uint8_t(1 + f[(i + 1) % 4]);
      p.vid[3] = std::uint8_t(9 + fi);
      if (!make_tet_piece(t, p, min_volume, true)) continue;
      out.volume += p.sign * p.volume;
      ++out.n;
    }
  }
}

namespace {

// Intersection of subject piece s with clipper piece c.  sd (if not null) holds the signed
// distances sd[q * c.np + k] of s.v[q] to c.pl[k].  Returns the signed volume appended.
double clip_pair(const ConvexPiece3& s, const ConvexPiece3& c, const double* sd, double sign, Polyhedron& poly,
                 std::vector<Tet>* tets) {
  // classify the subject's vertices against every clip plane
  unsigned cut = 0;
  for (int k = 0; k < c.np; ++k) {
    int nout = 0;
    if (sd) {
      for (int q = 0; q < s.nv; ++q) nout += sd[q * c.np + k] < 0.0;
    } else {
      for (int q = 0; q < s.nv; ++q) nout += signed_distance(c.pl[k], s.v[q]) < 0.0;
    }
    if (nout == s.nv) return 0.0;  // separated by this plane
    if (nout) cut |= 1u << k;
  }
  if (cut == 0 && s.nv == 4) {  // subject tet inside the clipper
    if (tets) tets->push_back(Tet{{s.v[0], s.v[1], s.v[2], s.v[3]}, sign * s.volume});
    return sign * s.volume;
  }
  if (s.nv == 4) poly.init_tet(s.v);
  else poly.init_hex(s.v);
  for (int k = 0; k < c.np; ++k)
    if ((cut >> k & 1u) && !poly.clip(c.pl[k])) return 0.0;
  // A result thinner than round-off (cells that merely touch) is dropped as a whole; otherwise
  // every fan tet of positive volume is kept, so genuine slivers (offset meshes) survive.
  Aabb both = s.box;
  both.add(c.box);
  const double h = std::min(s.box.diameter(), c.box.diameter());
  const double min_volume = kRoundTol * std::max(both.magnitude(), h) * h * h;
  if (tets) {
    const std::size_t n0 = tets->size();
    const double v = poly.tetrahedralize(*tets, 1.0, 0.0);
    if (!(v > min_volume)) {
      tets->resize(n0);
      return 0.0;
    }
    if (sign < 0)
      for (std::size_t q = n0; q < tets->size(); ++q) (*tets)[q].w = -(*tets)[q].w;
    return sign * v;
  }
  double v = 0.0;
  poly.for_each_tet([&](Vec3, Vec3, Vec3, Vec3, double t) {
    if (t > 0.0) v += t;
  });
  return v > min_volume ? sign * v : 0.0;
}

// Split cell (24 sub-tets sharing 15 points) against a single-piece cell: the distances of the
// 15 shared points to the clipper's planes are computed once per pair.
double split_vs_single(const CellPieces3& split, const ConvexPiece3& c, Polyhedron& poly, std::vector<Tet>* tets) {
  double dist[CellPieces3::kMaxPoints * 6];
  bool have[CellPieces3::kMaxPoints] = {};
  double sd[4 * 6];
  double sum = 0.0;
  for (int i = 0; i < split.n; ++i) {
    const ConvexPiece3& s = split.p[i];
    if (!overlaps(s.box, c.box)) continue;
    for (int q = 0; q < 4; ++q) {
      const int id = s.vid[q];
      if (!have[id]) {
        for (int k = 0; k < c.np; ++k) dist[id * 6 + k] = signed_distance(c.pl[k], split.pts[id]);
        have[id] = true;
      }
      for (int k = 0; k < c.np; ++k) sd[q * c.np + k] = dist[id * 6 + k];
    }
    sum += clip_pair(s, c, sd, s.sign * c.sign, poly, tets);
  }
  return sum;
}

}  // namespace

double intersect(const CellPieces3& a, const ConvexPiece3& b, std::vector<Tet>* tets) {
  if (a.n == 0 || !overlaps(a.box, b.box)) return 0.0;
  Polyhedron poly;
  // warped hex against a tet / planar hex: sub-tets are the subjects (as in the general rule)
  if (a.split) return split_vs_single(a, b, poly, tets);
  double sum = 0.0;
  for (int i = 0; i < a.n; ++i) {
    const ConvexPiece3& pa = a.p[i];
    if (!overlaps(pa.box, b.box)) continue;
    // the piece with fewer vertices is clipped by the planes of the other
    const bool a_subject = pa.nv <= b.nv;
    sum += clip_pair(a_subject ? pa : b, a_subject ? b : pa, nullptr, pa.sign * b.sign, poly, tets);
  }
  return sum;
}

double intersect(const CellPieces3& a, const CellPieces3& b, std::vector<Tet>* tets) {
  if (a.n == 0 || b.n == 0 || !overlaps(a.box, b.box)) return 0.0;
  if (b.n == 1 && (a.split || !b.split)) return intersect(a, b.p[0], tets);
  Polyhedron poly;
  if (b.split && a.n == 1) return split_vs_single(b, a.p[0], poly, tets);
  double sum = 0.0;
  for (int i = 0; i < a.n; ++i)
    for (int j = 0; j < b.n; ++j) {
      const ConvexPiece3 &pa = a.p[i], &pb = b.p[j];
      if (!overlaps(pa.box, pb.box)) continue;
      // the piece with fewer vertices is clipped by the planes of the other
      const bool a_subject = pa.nv <= pb.nv;
      sum += clip_pair(a_subject ? pa : pb, a_subject ? pb : pa, nullptr, pa.sign * pb.sign, poly, tets);
    }
  return sum;
}

double trilinear_hex_volume(const Vec3 v[8]) {
  static const int r[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                              {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  const double g[2] = {0.5 - 0.5 / std::sqrt(3.0), 0.5 + 0.5 / std::sqrt(3.0)};
  double vol = 0.0;
  for (int gi = 0; gi < 8; ++gi) {
    const double xi[3] = {g[gi & 1], g[(gi >> 1) & 1], g[(gi >> 2) & 1]};
    Vec3 J[3] = {};  // columns dx/dxi_d
    for (int a = 0; a < 8; ++a) {
      double f[3];
      for (int d = 0; d < 3; ++d) f[d] = r[a][d] ? xi[d] : 1.0 - xi[d];
      for (int d = 0; d < 3; ++d) {
        double dn = r[a][d] ? 1.0 : -1.0;
        for (int e = 0; e < 3; ++e)
          if (e != d) dn *= f[e];
        J[d] = J[d] + dn * v[a];
      }
    }
    vol += 0.125 * dot(J[0], cross(J[1], J[2]));
  }
  return vol;
}

// ---- mesh helpers --------------------------------------------------------------------------------

void cell_pieces(const Mesh& mesh, Index cell, CellPieces2& out) {
  const auto [blk, row] = mesh.locate_cell(cell);
  const CellBlock& B = mesh.cells[blk];
  const int n = nodes_per_cell(B.type);
  if (B.type != CellType::Triangle && B.type != CellType::Quadrilateral)
    throw std::invalid_argument("geom::cell_pieces: 2D cell must be a triangle or quadrilateral");
  Vec2 v[4];
  for (int k = 0; k < n; ++k) {
    const Index p = B.conn(row, k);
    v[k] = {mesh.points(p, 0), mesh.points(p, 1)};
  }
  make_pieces_2d(v, n, out);
}

void cell_pieces(const Mesh& mesh, Index cell, CellPieces3& out, HexMode mode) {
  const auto [blk, row] = mesh.locate_cell(cell);
  const CellBlock& B = mesh.cells[blk];
  Vec3 v[8];
  const int n = nodes_per_cell(B.type);
  if (B.type != CellType::Tetrahedron && B.type != CellType::Hexahedron)
    throw std::invalid_argument("geom::cell_pieces: 3D cell must be a tetrahedron or hexahedron");
  for (int k = 0; k < n; ++k) {
    const Index p = B.conn(row, k);
    v[k] = {mesh.points(p, 0), mesh.points(p, 1), mesh.points(p, 2)};
  }
  if (n == 4) make_pieces_tet(v, out);
  else make_pieces_hex(v, out, mode);
}

Aabb cell_box(const Mesh& mesh, const CellBlock& B, Index r) {
  Aabb b;
  for (Index k = 0; k < B.conn.cols(); ++k) {
    const Index p = B.conn(r, k);
    b.add(Vec3{mesh.points(p, 0), mesh.points(p, 1), mesh.points(p, 2)});
  }
  return b;
}

std::vector<Aabb> cell_boxes(const Mesh& mesh) {
  std::vector<Aabb> boxes;
  boxes.reserve(std::size_t(mesh.num_cells()));
  for (const CellBlock& B : mesh.cells)
    for (Index r = 0; r < B.size(); ++r) boxes.push_back(cell_box(mesh, B, r));
  return boxes;
}

std::vector<Aabb> cell_boxes(const Mesh& mesh, const std::vector<Index>& cells) {
  std::vector<Aabb> boxes;
  boxes.reserve(cells.size());
  for (Index c : cells) {
    const auto [blk, row] = mesh.locate_cell(c);
    boxes.push_back(cell_box(mesh, mesh.cells[std::size_t(blk)], row));
  }
  return boxes;
}

}  // namespace fracfsi::geom
