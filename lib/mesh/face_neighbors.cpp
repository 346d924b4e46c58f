#include "mesh/face_neighbors.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "base/error.hpp"

namespace fracfsi {

namespace {

constexpr int kQuadFaces[4][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}};
// gmsh/VTK hexahedron, counter-clockwise seen from outside (as geom/polyhedron.cpp)
constexpr int kHexFaces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                 {3, 7, 6, 2}, {0, 4, 7, 3}, {1, 2, 6, 5}};

using Key = std::array<Index, 4>;
struct KeyHash {
  std::size_t operator()(const Key& k) const {
    std::uint64_t h = 1469598103934665603ull;
    for (Index v : k) h = (h ^ std::uint64_t(v)) * 1099511628211ull;
    return std::size_t(h);
  }
};

struct FaceRef {
  Index cell;
  int face;
};

// Geometry of one face: corners, outward unit normal, centroid, measure, box.
struct FaceGeom {
  FaceRef ref;
  int nc = 0;
  std::array<Eigen::Vector3d, 4> x;
  Eigen::Vector3d n, c, lo, hi;
  double measure = 0, diameter = 0;
};

FaceGeom face_geometry(const Mesh& mesh, const CellBlock& b, Index row, Index cell, int f, int dim) {
  FaceGeom g;
  g.ref = {cell, f};
  g.nc = q1_face_size(b.type);
  const int* fn = q1_face_nodes(b.type, f);
  Eigen::Vector3d cc = Eigen::Vector3d::Zero();
  for (int i = 0; i < nodes_per_cell(b.type); ++i) cc += mesh.points.row(b.conn(row, i)).transpose();
  cc /= nodes_per_cell(b.type);
  g.c.setZero();
  for (int i = 0; i < g.nc; ++i) {
    g.x[std::size_t(i)] = mesh.points.row(b.conn(row, fn[i])).transpose();
    g.c += g.x[std::size_t(i)];
  }
  g.c /= g.nc;
  if (dim == 2) {
    const Eigen::Vector3d t = g.x[1] - g.x[0];
    g.measure = t.norm();
    g.n = Eigen::Vector3d(t.y(), -t.x(), 0.0);
  } else {
    g.n = (g.x[2] - g.x[0]).cross(g.x[3] - g.x[1]);
    g.measure = 0.5 * g.n.norm();
  }
  if (g.n.norm() > 0) g.n.normalize();
  if (g.n.dot(g.c - cc) < 0) g.n = -g.n;
  g.lo = g.hi = g.x[0];
  for (int i = 1; i < g.nc; ++i) {
    g.lo = g.lo.cwiseMin(g.x[std::size_t(i)]);
    g.hi = g.hi.cwiseMax(g.x[std::size_t(i)]);
  }
  g.diameter = (g.hi - g.lo).norm();
  return g;
}

// Every corner of s lies on face b (b convex and planar up to tol).
bool contains(const FaceGeom& b, const FaceGeom& s, double tol) {
  for (int i = 0; i < s.nc; ++i) {
    const Eigen::Vector3d& p = s.x[std::size_t(i)];
    if (std::abs(b.n.dot(p - b.c)) > tol) return false;
    for (int e = 0; e < b.nc; ++e) {
      const Eigen::Vector3d& a = b.x[std::size_t(e)];
      const Eigen::Vector3d& q = b.x[std::size_t((e + 1) % b.nc)];
      if (b.nc == 2) {  // segment: p between a and q
        const Eigen::Vector3d t = q - a;
        const double u = t.dot(p - a) / t.squaredNorm();
        if (u < -tol / t.norm() || u > 1 + tol / t.norm()) return false;
        break;
      }
      // inward edge normal within the face plane (orient: b's corners turn counter-clockwise about
      // orient * b.n)
      const double orient = b.n.dot((b.x[1] - b.x[0]).cross(b.x[2] - b.x[1])) >= 0 ? 1.0 : -1.0;
      const Eigen::Vector3d in = orient * b.n.cross(q - a).normalized();
      if (in.dot(p - a) < -tol) return false;
    }
  }
  return true;
}

FaceNeighbor make_pair(const FaceGeom& a, const FaceGeom& b, bool hanging, const FaceGeom& shared) {
  FaceNeighbor f;
  const bool swap = b.ref.cell < a.ref.cell;
  const FaceGeom& g0 = swap ? b : a;
  const FaceGeom& g1 = swap ? a : b;
  f.cell[0] = g0.ref.cell, f.cell[1] = g1.ref.cell;
  f.face[0] = g0.ref.face, f.face[1] = g1.ref.face;
  f.hanging = hanging;
  f.smaller = hanging ? (&shared == &g0 ? 0 : 1) : 0;
  f.normal = g0.n;
  f.num_corners = shared.nc;
  f.corners = shared.x;
  f.measure = shared.measure;
  return f;
}

}  // namespace

int q1_num_faces(CellType type) { return type == CellType::Hexahedron ? 6 : 4; }
int q1_face_size(CellType type) { return type == CellType::Hexahedron ? 4 : 2; }
const int* q1_face_nodes(CellType type, int face) {
  return type == CellType::Hexahedron ? kHexFaces[face] : kQuadFaces[face];
}

std::vector<FaceNeighbor> face_neighbors(const Mesh& mesh, const std::string& source,
                                         const std::vector<char>& flagged) {
  const CellType want = mesh.dim == 3 ? CellType::Hexahedron : CellType::Quadrilateral;
  struct Entry {
    Key key;
    FaceRef ref;
  };
  std::vector<Entry> faces;
  faces.reserve(std::size_t(mesh.num_cells()) * std::size_t(q1_num_faces(want)));
  double mag = 0;
  for (Index p = 0; p < mesh.num_points(); ++p) mag = std::max(mag, mesh.points.row(p).cwiseAbs().maxCoeff());
  Index offset = 0;
  for (const CellBlock& b : mesh.cells) {
    if (b.type != want)
      throw InputError(source + ": face neighbours need " + cell_type_name(want) + " cells, found " +
                       cell_type_name(b.type));
    const int nf = q1_num_faces(b.type), fs = q1_face_size(b.type);
    for (Index r = 0; r < b.size(); ++r)
      for (int f = 0; f < nf; ++f) {
        Key k{-1, -1, -1, -1};
        for (int i = 0; i < fs; ++i) k[std::size_t(i)] = b.conn(r, q1_face_nodes(b.type, f)[i]);
        std::sort(k.begin(), k.begin() + fs);
        faces.push_back({k, {offset + r, f}});
      }
    offset += b.size();
  }
  std::sort(faces.begin(), faces.end(), [](const Entry& x, const Entry& y) { return x.key < y.key; });

  auto geom = [&](const FaceRef& fr) {
    const auto [blk, row] = mesh.locate_cell(fr.cell);
    return face_geometry(mesh, mesh.cells[std::size_t(blk)], row, fr.cell, fr.face, mesh.dim);
  };
  auto wanted = [&](Index a, Index b) {
    return flagged.empty() || flagged[std::size_t(a)] || flagged[std::size_t(b)];
  };
  std::vector<FaceNeighbor> out;
  std::vector<FaceGeom> loose;
  for (std::size_t i = 0; i < faces.size();) {
    std::size_t j = i + 1;
    while (j < faces.size() && faces[j].key == faces[i].key) ++j;
    if (j - i > 2) throw InputError(source + ": a face is shared by more than two cells");
    if (j - i == 2) {
      if (wanted(faces[i].ref.cell, faces[i + 1].ref.cell)) {
        const FaceGeom a = geom(faces[i].ref);
        FaceGeom b = a;  // the same face seen from the other cell
        b.ref = faces[i + 1].ref;
        b.n = -a.n;
        out.push_back(make_pair(a, b, false, a));
      }
    } else {
      loose.push_back(geom(faces[i].ref));
    }
    i = j;
  }

  // Geometric matching of the loose faces: bucket grid (hash map) of the median face size; each face
  // is stored in every bucket its box touches, a face is looked up at its centroid.
  if (!loose.empty()) {
    std::vector<double> diam;
    for (const FaceGeom& g : loose) diam.push_back(g.diameter);
    std::nth_element(diam.begin(), diam.begin() + std::ptrdiff_t(diam.size() / 2), diam.end());
    const double H = std::max(diam[diam.size() / 2], 1e-300);
    const double tol = 64 * 2.220446049250313e-16 * std::max(mag, H);
    auto cell_of = [&](double x) { return std::int64_t(std::floor(x / H)); };
    auto key_of = [](std::int64_t i, std::int64_t j, std::int64_t k) {
      return Key{i, j, k, 0};
    };
    std::unordered_map<Key, std::vector<std::int32_t>, KeyHash> grid;
    for (std::size_t s = 0; s < loose.size(); ++s) {
      const FaceGeom& g = loose[s];
      for (std::int64_t k = cell_of(g.lo.z() - tol); k <= cell_of(g.hi.z() + tol); ++k)
        for (std::int64_t j = cell_of(g.lo.y() - tol); j <= cell_of(g.hi.y() + tol); ++j)
          for (std::int64_t i = cell_of(g.lo.x() - tol); i <= cell_of(g.hi.x() + tol); ++i)
            grid[key_of(i, j, k)].push_back(std::int32_t(s));
    }
    for (std::size_t s = 0; s < loose.size(); ++s) {
      const FaceGeom& g = loose[s];
      const auto it = grid.find(key_of(cell_of(g.c.x()), cell_of(g.c.y()), cell_of(g.c.z())));
      if (it == grid.end()) continue;
      for (std::int32_t bi : it->second) {
        const FaceGeom& b = loose[std::size_t(bi)];
        if (std::size_t(bi) == s || b.ref.cell == g.ref.cell || b.n.dot(g.n) > -1 + 1e-8) continue;
        const bool larger = b.measure > g.measure * (1 + 1e-9);
        const bool equal = !larger && b.measure >= g.measure * (1 - 1e-9);
        if (!larger && !(equal && std::size_t(bi) > s)) continue;
        if (!contains(b, g, tol)) continue;
        if (wanted(g.ref.cell, b.ref.cell)) out.push_back(make_pair(g, b, larger, g));
        break;
      }
    }
  }
  std::sort(out.begin(), out.end(), [](const FaceNeighbor& a, const FaceNeighbor& b) {
    if (a.cell[0] != b.cell[0]) return a.cell[0] < b.cell[0];
    if (a.cell[1] != b.cell[1]) return a.cell[1] < b.cell[1];
    return a.face[0] < b.face[0];
  });
  return out;
}

}  // namespace fracfsi
