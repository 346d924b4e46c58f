// Cut-cell geometry (transfer/cut_cells.hpp): fluid part, wall and ghost faces of every fluid cell.
//
// Per fluid cell K (docs/transfer-geometry.md, "Cut cells"):
//  * fluid part: pieces = {K}; every solid cell S whose box meets K's is subtracted from every piece
//    (geom/convex_difference: P \ S = union_k P ∩ {outside face k} ∩ {inside faces j < k}), so the
//    union of the solid cells is removed exactly once however the bodies touch or overlap. The
//    pieces are then split into simplices carrying a rule of degree volume_order.
//  * wall: every boundary facet of the solid mesh (a face of one solid cell only) that meets K,
//    clipped to K, minus the solid cells T != S (in the facet's plane). Coplanar cases:
//      - facet on a face of K: kept if its normal points into K (the fluid it bounds is in K),
//        dropped otherwise (it belongs to the neighbour cell);
//      - facet on a face of T with T on the fluid side (touching bodies, opposite normals): the
//        part on T's face is interior to the union and dropped;
//      - facet on a face of T with T on the solid side (same outward normal: overlapping bodies
//        with a common outer face): the part is kept by the lower-numbered of S and T only.
//  * ghost faces: mesh/face_neighbors pairs of active cells with at least one cut cell.
#include "transfer/cut_cells.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include "base/error.hpp"
#include "geom/convex_difference.hpp"
#include "geom/search.hpp"
#include "geom/simplex_quadrature.hpp"
#include "mesh/face_neighbors.hpp"

namespace fracfsi {

using namespace geom;

Index CutCells::count(CutState s) const { return Index(std::count(state.begin(), state.end(), s)); }

double CutCells::min_cut_fraction() const {
  double m = 1.0;
  for (std::size_t c = 0; c < state.size(); ++c)
    if (state[c] == CutState::Cut) m = std::min(m, fluid_fraction[c]);
  return m;
}

namespace {

// Piece counts above this are split into simplices before further clipping (fixed capacities of
// geom/polygon.hpp and geom/polyhedron.hpp).
constexpr int kSplitVertices2 = 24, kSplitVertices3 = 40;
// Round-off length / measure factors (geom/vec.hpp kRoundTol, relative to the coordinates).
constexpr double kTolFactor = 16 * kRoundTol;

Vec3 v3(const Eigen::Vector3d& x) { return {x.x(), x.y(), x.z()}; }
Eigen::Vector3d e3(Vec3 x) { return {x.x, x.y, x.z}; }

// The affine map of a fluid cell: x = x0 + J ref.
struct Affine {
  Eigen::Vector3d x0;
  Eigen::Matrix3d J, Jinv;
  Eigen::Vector3d ref(const Eigen::Vector3d& x) const { return Jinv * (x - x0); }
};

// One solid simplex: nodes, inward face planes (face i opposite node i), boundary-facet flags.
struct SolidCell {
  Vec3 v[4];
  Aabb box;
  Plane pl[4];
  Line2 ln[3];
  Eigen::Matrix3d bary_inv;  // (v_i - v_0)_{i=1..d} columns, inverted
  int region = -1;
  std::uint8_t boundary = 0;  // bit i: the face opposite node i is a boundary facet of the solid
  bool degenerate = false;
};

using FacetKey = std::array<Index, 3>;

std::vector<SolidCell> solid_cells(const Mesh& solid, int dim, std::vector<std::string>& region_names) {
  const CellType want = dim == 3 ? CellType::Tetrahedron : CellType::Triangle;
  const int nv = dim + 1;
  std::vector<SolidCell> out;
  out.reserve(std::size_t(solid.num_cells()));
  struct Facet {
    FacetKey key;
    std::int64_t cell;
    int face;
  };
  std::vector<Facet> facets;
  facets.reserve(std::size_t(solid.num_cells()) * std::size_t(nv));
  for (const CellBlock& b : solid.cells) {
    if (b.type != want)
      throw InputError(std::string("solid mesh: cut cells need ") + cell_type_name(want) + " cells, found " +
                       cell_type_name(b.type));
    for (Index r = 0; r < b.size(); ++r) {
      SolidCell s;
      for (int i = 0; i < nv; ++i) {
        s.v[i] = v3(solid.points.row(b.conn(r, i)).transpose());
        s.box.add(s.v[i]);
      }
      for (int i = 0; i < nv; ++i) {
        FacetKey f{-1, -1, -1};
        for (int j = 1, m = 0; j < nv; ++j) f[std::size_t(m++)] = b.conn(r, (i + j) % nv);
        std::sort(f.begin(), f.begin() + dim);
        facets.push_back({f, std::int64_t(out.size()), i});
      }
      Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
      for (int i = 1; i < nv; ++i) M.col(i - 1) = e3(s.v[i] - s.v[0]);
      const double det = M.determinant();
      const double h = s.box.diameter();
      s.degenerate = !(std::abs(det) > kTolFactor * std::pow(h, dim));
      if (!s.degenerate) s.bary_inv = M.inverse();
      for (int i = 0; i < nv && !s.degenerate; ++i) {
        const Vec3 a = s.v[(i + 1) % nv], b2 = s.v[(i + 2) % nv];
        if (dim == 3) {
          const Vec3 c = s.v[(i + 3) % nv];
          Vec3 n = cross(b2 - a, c - a);
          if (dot(n, s.v[i] - a) < 0) n = -1.0 * n;
          s.pl[i] = plane_from_normal(n, a);
        } else {
          Line2 l = line_left_of({a.x, a.y}, {b2.x, b2.y});
          if (signed_distance(l, Vec2{s.v[i].x, s.v[i].y}) < 0) l = flipped(l);
          s.ln[i] = l;
        }
      }
      out.push_back(s);
    }
  }
  // boundary facets: keys that occur once
  std::sort(facets.begin(), facets.end(), [](const Facet& a, const Facet& b) { return a.key < b.key; });
  for (std::size_t i = 0; i < facets.size();) {
    std::size_t j = i + 1;
    while (j < facets.size() && facets[j].key == facets[i].key) ++j;
    if (j == i + 1) out[std::size_t(facets[i].cell)].boundary |= std::uint8_t(1u << facets[i].face);
    i = j;
  }
  for (const auto& [name, cells] : solid.regions) {
    const int id = int(region_names.size());
    region_names.push_back(name);
    for (Index c : cells)
      if (c >= 0 && c < Index(out.size()) && out[std::size_t(c)].region < 0) out[std::size_t(c)].region = id;
  }
  return out;
}

// Nodes of fluid cell `cell` and its affine map; InputError unless Q1 and affine.
Affine fluid_affine(const Mesh& fluid, Index cell, Eigen::Vector3d x[8]) {
  const auto [blk, row] = fluid.locate_cell(cell);
  const CellBlock& b = fluid.cells[std::size_t(blk)];
  const int nv = fluid.dim == 3 ? 8 : 4;
  for (int i = 0; i < nv; ++i) x[i] = fluid.points.row(b.conn(row, i)).transpose();
  Affine a;
  a.x0 = x[0];
  a.J.setIdentity();
  a.J.col(0) = x[1] - x[0];
  a.J.col(1) = x[3] - x[0];
  if (fluid.dim == 3) a.J.col(2) = x[4] - x[0];
  static const int kRef[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                 {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  double h = 0, mag = 0;
  for (int i = 0; i < nv; ++i) {
    h = std::max(h, (x[i] - x[0]).norm());
    mag = std::max(mag, x[i].cwiseAbs().maxCoeff());
  }
  for (int i = 0; i < nv; ++i) {
    const Eigen::Vector3d r(kRef[i][0], kRef[i][1], kRef[i][2]);
    if ((a.x0 + a.J * r - x[i]).norm() > 1e-10 * h + kTolFactor * mag)
      throw InputError("fluid mesh: cell " + std::to_string(cell) +
                       " is not affine (cut cells need parallelogram / parallelepiped cells)");
  }
  const double det = a.J.determinant();
  if (!(std::abs(det) > 0)) throw InputError("fluid mesh: cell " + std::to_string(cell) + " is degenerate");
  a.Jinv = a.J.inverse();
  return a;
}


// Scratch buffers of the per-cell quadrature (reused across cells).
struct CellWork {
  std::vector<Tet> tets;
  std::vector<Triangle2> tris;
  std::vector<Triangle3> tris3;
  std::vector<QuadPoint> qp;
};

// ---- per-dimension geometry (2D: polygons / segments / lines, 3D: polyhedra / polygons / planes)

struct Geo2 {
  using Piece = Polygon2;
  using Wall = Segment2;
  using Half = Line2;
  using Pt = Vec2;
  static constexpr int kSolidFaces = 3, kCellFaces = 4;
  static Pt pt(Vec3 x) { return {x.x, x.y}; }
  static Pt pt(Vec2 x) { return x; }
  static Vec3 normal(const Half& h) { return {h.n.x, h.n.y, 0.0}; }
  static const Half* planes(const SolidCell& s) { return s.ln; }
  static Wall facet(const SolidCell& s, int i) { return {pt(s.v[(i + 1) % 3]), pt(s.v[(i + 2) % 3])}; }
  static int num_vertices(const Wall&) { return 2; }
  static Pt vertex(const Wall& w, int i) { return i == 0 ? w.a : w.b; }
  static bool clip_wall(Wall& w, const Half& h, double) { return clip(w, h); }
  // K as a counter-clockwise polygon and its inward edge lines.
  static Piece cell(const Eigen::Vector3d* x, Half* planes) {
    Piece p;
    p.n = 4;
    for (int i = 0; i < 4; ++i) p.v[i] = {x[i].x(), x[i].y()};
    if (area(p) < 0) std::swap(p.v[1], p.v[3]);
    for (int i = 0; i < 4; ++i) planes[i] = line_left_of(p.v[i], p.v[(i + 1) % 4]);
    return p;
  }
  static void split(std::vector<Piece>& p, double min_measure) { split_large(p, kSplitVertices2, min_measure); }
  static void volume_points(const std::vector<Piece>& pieces, int order, double min_measure, CellWork& w);
  static void wall_points(const std::vector<Wall>& pieces, int order, double min_measure, CellWork& w);
};

struct Geo3 {
  using Piece = Polyhedron;
  using Wall = Polygon3;
  using Half = Plane;
  using Pt = Vec3;
  static constexpr int kSolidFaces = 4, kCellFaces = 6;
  static Pt pt(Vec3 x) { return x; }
  static Vec3 normal(const Half& h) { return h.n; }
  static const Half* planes(const SolidCell& s) { return s.pl; }
  static Wall facet(const SolidCell& s, int i) {
    Wall w;
    w.n = 3;
    for (int j = 0; j < 3; ++j) w.v[j] = s.v[(i + 1 + j) % 4];
    return w;
  }
  static int num_vertices(const Wall& w) { return w.n; }
  static Pt vertex(const Wall& w, int i) { return w.v[i]; }
  static bool clip_wall(Wall& w, const Half& h, double tol) { return clip(w, h, tol); }
  static Piece cell(const Eigen::Vector3d* x, Half* planes) {
    static const int kFaces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                     {3, 7, 6, 2}, {0, 4, 7, 3}, {1, 2, 6, 5}};
    Vec3 v[8];
    for (int i = 0; i < 8; ++i) v[i] = v3(x[i]);
    if (det3(v[0], v[1], v[3], v[4]) < 0) {  // mirrored node order: swap the two node layers
      for (int i = 0; i < 4; ++i) std::swap(v[i], v[i + 4]);
    }
    Vec3 c{0, 0, 0};
    for (int i = 0; i < 8; ++i) c = c + 0.125 * v[i];
    for (int f = 0; f < 6; ++f) {
      const int* q = kFaces[f];
      Vec3 n = cross(v[q[2]] - v[q[0]], v[q[3]] - v[q[1]]);
      if (dot(n, c - v[q[0]]) < 0) n = -1.0 * n;
      planes[f] = plane_from_normal(n, 0.25 * (v[q[0]] + v[q[1]] + v[q[2]] + v[q[3]]));
    }
    Piece p;
    p.init_hex(v);
    return p;
  }
  static void split(std::vector<Piece>& p, double min_measure) { split_large(p, kSplitVertices3, min_measure); }
  static void volume_points(const std::vector<Piece>& pieces, int order, double min_measure, CellWork& w);
  static void wall_points(const std::vector<Wall>& pieces, int order, double min_measure, CellWork& w);
};

void Geo2::volume_points(const std::vector<Piece>& pieces, int order, double min_measure, CellWork& w) {
  w.tris.clear();
  Triangle2 buf[kMaxPolygonVertices];
  for (const Piece& p : pieces) {
    const int n = triangulate(p, buf);
    for (int i = 0; i < n; ++i)
      if (buf[i].area > min_measure) w.tris.push_back(buf[i]);
  }
  w.qp.clear();
  append_quadrature(w.tris.data(), w.tris.size(), order, w.qp);
}

void Geo3::volume_points(const std::vector<Piece>& pieces, int order, double min_measure, CellWork& w) {
  w.tets.clear();
  for (const Piece& p : pieces) p.tetrahedralize(w.tets, 1.0, min_measure);
  w.qp.clear();
  append_quadrature(w.tets.data(), w.tets.size(), order, w.qp);
}

void Geo2::wall_points(const std::vector<Wall>& pieces, int order, double min_measure, CellWork& w) {
  const SimplexRule& r = line_rule(order);
  w.qp.clear();
  for (const Wall& s : pieces) {
    const double len = measure(s);
    if (!(len > min_measure)) continue;
    for (int i = 0; i < r.size(); ++i) {
      const Vec2 x = r.bary[2 * std::size_t(i)] * s.a + r.bary[2 * std::size_t(i) + 1] * s.b;
      w.qp.push_back({{x.x, x.y, 0.0}, r.w[std::size_t(i)] * len});
    }
  }
}

void Geo3::wall_points(const std::vector<Wall>& pieces, int order, double min_measure, CellWork& w) {
  w.tris3.clear();
  for (const Wall& p : pieces) triangulate(p, min_measure, w.tris3);
  w.qp.clear();
  append_quadrature(w.tris3.data(), w.tris3.size(), order, w.qp);
}

// Planes of solid cell T that bound its part of a wall facet of S (outward normal n, vertices fv),
// after the coplanar rules of the file comment. Returns false if T covers no part of the facet.
template <class G>
bool facet_planes(const typename G::Half* tp, const typename G::Wall& f, Vec3 n, bool t_before_s, double tol,
                  typename G::Half* out, int& nout) {
  nout = 0;
  for (int j = 0; j < G::kSolidFaces; ++j) {
    bool coplanar = true;
    for (int i = 0; i < G::num_vertices(f) && coplanar; ++i)
      coplanar = std::abs(signed_distance(tp[j], G::vertex(f, i))) <= tol;
    if (!coplanar) {
      out[nout++] = tp[j];
      continue;
    }
    if (dot(G::normal(tp[j]), n) > 0) continue;  // T on the fluid side: its face covers the part
    if (t_before_s) continue;                     // same side, T numbered first: T keeps that wall
    return false;                                 // same side: S keeps it
  }
  return true;
}

template <class G>
struct Work : CellWork {
  std::vector<Index> cand;
  std::vector<typename G::Piece> p, q;
  std::vector<typename G::Wall> wp, wq;
};

// Compensated (Neumaier) sum: the totals add up to 10^6 equal cell volumes, where naive summation
// loses ~n eps relative.
struct Sum {
  double s = 0, c = 0;
  void add(double x) {
    const double t = s + x;
    c += std::abs(s) >= std::abs(x) ? (s - t) + x : (x - t) + s;
    s = t;
  }
  double value() const { return s + c; }
};

struct CellResult {
  CutState state = CutState::Fluid;
  double fraction = 1.0;
};

// The fluid part and wall of one fluid cell (nodes x, affine map a), appended to vol / wall.
template <class G>
CellResult cut_cell(const Eigen::Vector3d* x, const Affine& a, const std::vector<SolidCell>& solid,
                    const AabbTree& tree, const CutOptions& opt, Work<G>& w, std::vector<CutPoint>& vol,
                    std::vector<WallPoint>& wall, int dim) {
  using Wall = typename G::Wall;
  using Half = typename G::Half;
  Half kp[G::kCellFaces];
  Aabb box;
  const int nv = dim == 3 ? 8 : 4;
  for (int i = 0; i < nv; ++i) box.add(v3(x[i]));
  const double h = box.diameter(), mag = std::max(box.magnitude(), h);
  const double tol = kTolFactor * mag;
  const double min_vol = kRoundTol * mag * std::pow(h, dim - 1), min_wall = kRoundTol * mag * std::pow(h, dim - 2);
  const double cell_vol = std::abs(a.J.determinant());

  w.cand.clear();
  tree.query(box, w.cand);
  w.p.clear();
  w.p.push_back(G::cell(x, kp));
  CellResult res;
  if (w.cand.empty()) return res;

  if (opt.volume_method == CutVolumeMethod::Subtract) {
    // fluid part: K minus every candidate solid cell
    for (Index s : w.cand) {
      const SolidCell& S = solid[std::size_t(s)];
      if (S.degenerate) continue;
      w.q.clear();
      for (const auto& P : w.p) subtract(P, G::planes(S), G::kSolidFaces, tol, min_vol, w.q);
      std::swap(w.p, w.q);
      G::split(w.p, min_vol);
      if (w.p.empty()) break;
    }
  } else {
    // fluid part: K split by the planes of the boundary facets crossing it (a piece only where the
    // facet's box meets the piece's), then the pieces inside the union dropped. No boundary facet
    // crosses a final piece, so each lies inside or outside the union as a whole.
    for (Index s : w.cand) {
      const SolidCell& S = solid[std::size_t(s)];
      if (S.degenerate || !S.boundary) continue;
      for (int i = 0; i < G::kSolidFaces; ++i) {
        if (!(S.boundary & (1u << i))) continue;
        Aabb fb;
        for (int j = 1; j <= dim; ++j) fb.add(S.v[(i + j) % (dim + 1)]);
        fb = fb.padded(0.0, tol);
        if (!overlaps(fb, box)) continue;
        w.q.clear();
        for (const auto& P : w.p) {
          if (overlaps(fb, bounding_box(P)))
            split(P, G::planes(S)[i], tol, min_vol, w.q);
          else
            w.q.push_back(P);
        }
        std::swap(w.p, w.q);
        G::split(w.p, min_vol);
      }
    }
    w.q.clear();
    for (const auto& P : w.p) {
      const Vec3 c = vertex_mean(P);
      bool inside = false;
      for (std::size_t k = 0; k < w.cand.size() && !inside; ++k) {
        const SolidCell& S = solid[std::size_t(w.cand[k])];
        if (S.degenerate) continue;
        inside = true;
        for (int j = 0; j < G::kSolidFaces && inside; ++j)
          inside = signed_distance(G::planes(S)[j], G::pt(c)) >= -tol;
      }
      if (!inside) w.q.push_back(P);
    }
    std::swap(w.p, w.q);
  }
  double fluid_vol = 0;
  for (const auto& P : w.p) fluid_vol += measure(P);
  res.fraction = std::min(1.0, fluid_vol / cell_vol);
  if (res.fraction < opt.solid_fraction_tol) {
    res.state = CutState::Solid;
    res.fraction = std::max(0.0, res.fraction);
    return res;
  }

  // wall: boundary facets of the candidates, clipped to K, minus the other candidates
  const std::size_t wall0 = wall.size();
  for (Index s : w.cand) {
    const SolidCell& S = solid[std::size_t(s)];
    if (S.degenerate || !S.boundary) continue;
    for (int i = 0; i < G::kSolidFaces; ++i) {
      if (!(S.boundary & (1u << i))) continue;
      const Wall f = G::facet(S, i);
      const Vec3 n = -1.0 * G::normal(G::planes(S)[i]);
      // clip to K; a facet on a face of K is kept only if its normal points into K
      Wall c = f;
      bool keep = true;
      for (int k = 0; k < G::kCellFaces && keep; ++k) {
        bool coplanar = true;
        for (int j = 0; j < G::num_vertices(f) && coplanar; ++j)
          coplanar = std::abs(signed_distance(kp[k], G::vertex(f, j))) <= tol;
        if (coplanar)
          keep = dot(n, G::normal(kp[k])) > 0;
        else
          keep = G::clip_wall(c, kp[k], tol);
      }
      if (!keep || !(measure(c) > min_wall)) continue;
      w.wp.clear();
      w.wp.push_back(c);
      for (Index t : w.cand) {
        if (t == s || solid[std::size_t(t)].degenerate) continue;
        Half tp[G::kSolidFaces];
        int ntp = 0;
        if (!facet_planes<G>(G::planes(solid[std::size_t(t)]), f, n, t < s, tol, tp, ntp)) continue;
        w.wq.clear();
        for (const Wall& q : w.wp) subtract(q, tp, ntp, tol, min_wall, w.wq);
        std::swap(w.wp, w.wq);
        if (w.wp.empty()) break;
      }
      if (w.wp.empty()) continue;
      G::wall_points(w.wp, opt.wall_order, min_wall, w);
      const Eigen::Vector3d ne = e3(n);
      for (const QuadPoint& q : w.qp) {
        WallPoint p;
        p.x = e3(q.x);
        p.ref = a.ref(p.x);
        p.w = q.w;
        p.normal = ne;
        p.solid_cell = s;
        const Eigen::Vector3d l = S.bary_inv * (p.x - e3(S.v[0]));
        p.bary.setZero();
        p.bary(0) = 1.0 - l.head(dim).sum();
        p.bary.segment(1, dim) = l.head(dim);
        p.region = S.region;
        wall.push_back(p);
      }
    }
  }
  const bool has_wall = wall.size() > wall0;
  if (!has_wall && fluid_vol >= cell_vol * (1 - 1e-13)) {
    res.fraction = 1.0;
    return res;  // Fluid: nothing of the solid in K (up to round-off)
  }
  res.state = CutState::Cut;
  G::volume_points(w.p, opt.volume_order, min_vol, w);
  for (const QuadPoint& q : w.qp) {
    CutPoint p;
    p.x = e3(q.x);
    p.ref = a.ref(p.x);
    p.w = q.w;
    vol.push_back(p);
  }
  return res;
}

// Gauss points (2 per direction) on a ghost face, in both cells' reference coordinates.
GhostFace ghost_face(const FaceNeighbor& f, const Affine& a0, const Affine& a1) {
  GhostFace g;
  g.cell[0] = f.cell[0], g.cell[1] = f.cell[1];
  g.normal = f.normal;
  const double r = 0.5 / std::sqrt(3.0), t[2] = {0.5 - r, 0.5 + r};
  const auto& c = f.corners;
  if (f.num_corners == 2) {
    g.h = (c[1] - c[0]).norm();
    for (double u : t) {
      g.x.push_back(c[0] + u * (c[1] - c[0]));
      g.w.push_back(0.5 * f.measure);
    }
  } else {
    g.h = 0;
    for (int i = 0; i < 4; ++i) g.h = std::max(g.h, (c[std::size_t((i + 1) % 4)] - c[std::size_t(i)]).norm());
    // bilinear map of the face (exact for the parallelogram faces of affine cells)
    for (double v : t)
      for (double u : t) {
        g.x.push_back((1 - u) * (1 - v) * c[0] + u * (1 - v) * c[1] + u * v * c[2] + (1 - u) * v * c[3]);
        g.w.push_back(0.25 * f.measure);
      }
  }
  for (const Eigen::Vector3d& x : g.x) {
    g.ref0.push_back(a0.ref(x));
    g.ref1.push_back(a1.ref(x));
  }
  return g;
}

template <class G>
void compute_all(const Mesh& fluid, const std::vector<SolidCell>& solid, const CutOptions& opt, CutCells& out) {
  std::vector<Aabb> boxes;
  boxes.reserve(solid.size());
  for (const SolidCell& s : solid) boxes.push_back(s.box);
  const AabbTree tree(std::move(boxes));
  const Index n = fluid.num_cells();
  std::vector<Affine> maps(static_cast<std::size_t>(n));
  Work<G> w;
  Eigen::Vector3d x[8];
  out.state.assign(std::size_t(n), CutState::Fluid);
  out.fluid_fraction.assign(std::size_t(n), 1.0);
  out.volume_offset.assign(std::size_t(n) + 1, 0);
  out.wall_offset.assign(std::size_t(n) + 1, 0);
  Sum volume, measure;
  for (Index c = 0; c < n; ++c) {
    maps[std::size_t(c)] = fluid_affine(fluid, c, x);
    const CellResult r = cut_cell<G>(x, maps[std::size_t(c)], solid, tree, opt, w, out.volume, out.wall, fluid.dim);
    if (r.state == CutState::Solid) out.wall.resize(std::size_t(out.wall_offset[std::size_t(c)]));
    out.state[std::size_t(c)] = r.state;
    out.fluid_fraction[std::size_t(c)] = r.fraction;
    out.volume_offset[std::size_t(c) + 1] = Index(out.volume.size());
    out.wall_offset[std::size_t(c) + 1] = Index(out.wall.size());
    const double cell_vol = std::abs(maps[std::size_t(c)].J.determinant());
    volume.add(r.fraction * cell_vol);
  }
  for (const WallPoint& p : out.wall) measure.add(p.w);
  out.fluid_volume = volume.value();
  out.wall_measure = measure.value();
  if (!opt.ghost_faces) return;
  std::vector<char> cut(std::size_t(n), 0);
  for (Index c = 0; c < n; ++c) cut[std::size_t(c)] = out.state[std::size_t(c)] == CutState::Cut;
  for (const FaceNeighbor& f : face_neighbors(fluid, "fluid mesh", cut)) {
    const CutState s0 = out.state[std::size_t(f.cell[0])], s1 = out.state[std::size_t(f.cell[1])];
    if (s0 == CutState::Solid || s1 == CutState::Solid) continue;
    if (s0 != CutState::Cut && s1 != CutState::Cut) continue;
    out.ghost_faces.push_back(ghost_face(f, maps[std::size_t(f.cell[0])], maps[std::size_t(f.cell[1])]));
  }
}

}  // namespace

CutCells compute_cut_cells(const Mesh& fluid, const Mesh& solid, const CutOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  if (fluid.dim != 2 && fluid.dim != 3) throw InputError("fluid mesh: cut cells need a 2D or 3D mesh");
  if (solid.dim != fluid.dim)
    throw InputError("solid mesh: dimension " + std::to_string(solid.dim) + " differs from the fluid mesh's " +
                     std::to_string(fluid.dim));
  const CellType want = fluid.dim == 3 ? CellType::Hexahedron : CellType::Quadrilateral;
  for (const CellBlock& b : fluid.cells)
    if (b.type != want)
      throw InputError(std::string("fluid mesh: cut cells need Q1 ") + cell_type_name(want) + " cells, found " +
                       cell_type_name(b.type));
  CutCells out;
  out.dim = fluid.dim;
  const std::vector<SolidCell> cells = solid_cells(solid, fluid.dim, out.region_names);
  if (fluid.dim == 3)
    compute_all<Geo3>(fluid, cells, opt, out);
  else
    compute_all<Geo2>(fluid, cells, opt, out);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace fracfsi
