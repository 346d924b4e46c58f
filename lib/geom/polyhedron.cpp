#include "geom/polyhedron.hpp"

#include <stdexcept>

namespace fracfsi::geom {

namespace {

// Neighbour tables derived from the outward counter-clockwise face cycles: for consecutive
// (u, v, w) on a face, the successor of u around v is w (see the rotation convention).
template <int NV, int NF, int FS>
struct Rotation {
  std::uint8_t nbr[NV][3];
  explicit Rotation(const int (&faces)[NF][FS]) {
    int succ[NV][NV];
    for (auto& r : succ)
      for (int& x : r) x = -1;
    for (const auto& f : faces)
      for (int i = 0; i < FS; ++i) succ[f[(i + 1) % FS]][f[i]] = f[(i + 2) % FS];
    for (int v = 0; v < NV; ++v) {
      int a = 0;
      while (succ[v][a] < 0) ++a;
      nbr[v][0] = std::uint8_t(a);
      nbr[v][1] = std::uint8_t(succ[v][nbr[v][0]]);
      nbr[v][2] = std::uint8_t(succ[v][nbr[v][1]]);
    }
  }
};

// Positively oriented tet (det[v1-v0, v2-v0, v3-v0] > 0): faces counter-clockwise from outside.
constexpr int kTetFaces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
// gmsh/VTK hexahedron: faces counter-clockwise seen from outside.
constexpr int kHexFaces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                 {3, 7, 6, 2}, {0, 4, 7, 3}, {1, 2, 6, 5}};

const Rotation<4, 4, 3>& tet_rotation() {
  static const Rotation<4, 4, 3> r(kTetFaces);
  return r;
}
const Rotation<8, 6, 4>& hex_rotation() {
  static const Rotation<8, 6, 4> r(kHexFaces);
  return r;
}

}  // namespace

Plane plane_from_normal(Vec3 n, Vec3 point) {
  const double len = norm(n);
  Plane p;
  if (!(len > 0.0)) return p;
  p.n = (1.0 / len) * n;
  p.d = -dot(p.n, point);
  return p;
}

void Polyhedron::finish_init(int nv, const Vec3* v, const std::uint8_t (*nbr)[3]) {
  nv_ = nv;
  for (int i = 0; i < nv; ++i) {
    pos_[i] = v[i];
    nbr_[i][0] = nbr[i][0];
    nbr_[i][1] = nbr[i][1];
    nbr_[i][2] = nbr[i][2];
  }
}

void Polyhedron::init_tet(const Vec3 v[4]) {
  if (det3(v[0], v[1], v[2], v[3]) >= 0) {
    finish_init(4, v, tet_rotation().nbr);
  } else {
    const Vec3 w[4] = {v[0], v[2], v[1], v[3]};
    finish_init(4, w, tet_rotation().nbr);
  }
}

void Polyhedron::init_hex(const Vec3 v[8]) { finish_init(8, v, hex_rotation().nbr); }

bool Polyhedron::clip(const Plane& pl) {
  if (nv_ == 0) return false;
  double sd[kMaxPolyhedronVertices];
  int idx[kMaxPolyhedronVertices];  // 1 = clipped; later reused as the compaction map
  int nout = 0;
  for (int v = 0; v < nv_; ++v) {
    sd[v] = signed_distance(pl, pos_[v]);
    idx[v] = sd[v] < 0.0;
    nout += idx[v];
  }
  if (nout == 0) return true;
  if (nout == nv_) {
    nv_ = 0;
    return false;
  }

  // one new vertex on every cut edge, linked to its inside end point
  const int onv = nv_;
  for (int vcur = 0; vcur < onv; ++vcur) {
    if (idx[vcur]) continue;
    for (int k = 0; k < 3; ++k) {
      const int vnext = nbr_[vcur][k];
      if (!idx[vnext]) continue;
      if (nv_ >= kMaxPolyhedronVertices) throw std::length_error("geom::Polyhedron: too many vertices");
      const double t = sd[vcur] / (sd[vcur] - sd[vnext]);  // sd[vcur] >= 0 > sd[vnext]
      pos_[nv_] = pos_[vcur] + t * (pos_[vnext] - pos_[vcur]);
      nbr_[nv_][0] = std::uint8_t(vcur);
      nbr_[vcur][k] = std::uint8_t(nv_);
      idx[nv_] = 0;
      ++nv_;
    }
  }
  // link the new vertices around the cap: from each new vertex walk its old face to the next one
  for (int vstart = onv; vstart < nv_; ++vstart) {
    int vcur = vstart, vnext = nbr_[vcur][0];
    do {
      const int np = nbr_[vnext][0] == vcur ? 0 : (nbr_[vnext][1] == vcur ? 1 : 2);
      vcur = vnext;
      vnext = nbr_[vcur][np == 2 ? 0 : np + 1];
    } while (vcur < onv);
    nbr_[vstart][2] = std::uint8_t(vcur);
    nbr_[vcur][1] = std::uint8_t(vstart);
  }
  // compact: drop clipped vertices, renumber neighbours
  int m = 0;
  for (int v = 0; v < nv_; ++v) {
    if (idx[v]) continue;
    pos_[m] = pos_[v];
    nbr_[m][0] = nbr_[v][0];
    nbr_[m][1] = nbr_[v][1];
    nbr_[m][2] = nbr_[v][2];
    idx[v] = m++;
  }
  nv_ = m;
  for (int v = 0; v < nv_; ++v)
    for (int k = 0; k < 3; ++k) nbr_[v][k] = std::uint8_t(idx[nbr_[v][k]]);
  return nv_ >= 4;
}

double Polyhedron::volume() const {
  double vol = 0.0;
  for_each_tet([&](Vec3, Vec3, Vec3, Vec3, double v) { vol += v; });
  return vol;
}

int Polyhedron::num_faces() const {
  if (nv_ < 4) return 0;
  std::uint8_t mark[kMaxPolyhedronVertices][3] = {};
  int faces = 0;
  for (int v = 0; v < nv_; ++v)
    for (int k = 0; k < 3; ++k) {
      if (mark[v][k]) continue;
      ++faces;
      int a = v, ka = k, m = 0;
      do {
        mark[a][ka] = 1;
        const int b = nbr_[a][ka];
        const int ib = nbr_[b][0] == a ? 0 : (nbr_[b][1] == a ? 1 : 2);
        ka = ib == 2 ? 0 : ib + 1;
        a = b;
      } while (a != v && ++m < nv_);
    }
  return faces;
}

double Polyhedron::tetrahedralize(std::vector<Tet>& out, double sign, double min_volume) const {
  double sum = 0.0;
  for_each_tet([&](Vec3 a, Vec3 b, Vec3 c, Vec3 d, double vol) {
    if (!(vol > min_volume)) return;
    out.push_back(Tet{{a, b, c, d}, sign * vol});
    sum += sign * vol;
  });
  return sum;
}

}  // namespace fracfsi::geom
