#include "mesh/refine.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "base/error.hpp"

namespace fracfsi {

namespace {

// Dyadic coordinates of the keys: a coarse cell is [0, 2^kKeyLevel]^dim, so that the quarter
// points of the finest leaves (balance checks) are integers.
constexpr int kKeyLevel = RefinementForest::kMaxLevel + 2;
constexpr std::int64_t kN = std::int64_t(1) << kKeyLevel;

// Local node number of the reference corner with bits (bx, by, bz), gmsh/VTK order.
int corner(int bx, int by, int bz) { return (by ? (bx ? 2 : 3) : (bx ? 1 : 0)) + 4 * bz; }
int corner(const std::array<int, 3>& b) { return corner(b[0], b[1], b[2]); }

enum KeyType : std::int8_t { kVertex = 0, kEdge = 1, kFace = 2, kInterior = 3 };

}  // namespace

struct RefinementForest::Key {
  std::int64_t id[3] = {-1, -1, -1};
  std::int64_t c[3] = {0, 0, 0};
  std::int8_t type = kVertex;
  bool operator==(const Key& o) const {
    return type == o.type && id[0] == o.id[0] && id[1] == o.id[1] && id[2] == o.id[2] && c[0] == o.c[0] &&
           c[1] == o.c[1] && c[2] == o.c[2];
  }
};

struct RefinementForest::KeyHash {
  size_t operator()(const Key& k) const {
    std::uint64_t h = std::uint64_t(k.type) * 0x9E3779B97F4A7C15ull;
    auto mix = [&](std::int64_t v) {
      h ^= std::uint64_t(v) + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
    };
    for (int a = 0; a < 3; ++a) mix(k.id[a]);
    for (int a = 0; a < 3; ++a) mix(k.c[a]);
    return size_t(h);
  }
};

RefinementForest::RefinementForest(const Mesh& coarse, const std::string& source)
    : points_(coarse.points), regions_(coarse.regions), boundaries_(coarse.boundaries) {
  dim_ = coarse.dim;
  if (dim_ != 2 && dim_ != 3) throw InputError(source + ": mesh dimension must be 2 or 3");
  type_ = dim_ == 2 ? CellType::Quadrilateral : CellType::Hexahedron;
  facet_type_ = dim_ == 2 ? CellType::Line : CellType::Quadrilateral;
  if (!coarse.constraints.empty())
    throw InputError(source + ": /mesh/constraints: the mesh already has hanging nodes; refine its conforming "
                     "parent instead");
  Index n = 0;
  for (const auto& b : coarse.cells) {
    if (b.type != type_)
      throw InputError(source + ": /mesh/cells/" + cell_type_name(b.type) + ": refine-by-indicator needs " +
                       cell_type_name(type_) + " cells in " + std::to_string(dim_) + "D (box-mesh without --simplex)");
    n += b.size();
  }
  const int nc = nodes_per_cell(type_);
  conn_.resize(n, nc);
  Index r = 0;
  for (const auto& b : coarse.cells)
    for (Index e = 0; e < b.size(); ++e, ++r) conn_.row(r) = b.conn.row(e);
  leaves_.resize(size_t(n));
  for (Index c = 0; c < n; ++c) leaves_[size_t(c)].coarse = c;

  // Coarse edges and faces (for uniform_node_count), by their sorted corner ids.
  {
    std::set<std::array<Index, 2>> edges;
    std::set<std::array<Index, 4>> faces;
    for (Index c = 0; c < n; ++c) {
      for (int a = 0; a < dim_; ++a)
        for (int m = 0; m < (1 << (dim_ - 1)); ++m) {
          std::array<int, 3> b0{0, 0, 0};
          int bit = 0;
          for (int o = 0; o < dim_; ++o)
            if (o != a) b0[o] = (m >> bit++) & 1;
          std::array<int, 3> b1 = b0;
          b1[a] = 1;
          std::array<Index, 2> e{conn_(c, corner(b0)), conn_(c, corner(b1))};
          std::sort(e.begin(), e.end());
          edges.insert(e);
        }
      if (dim_ == 3)
        for (int f = 0; f < 3; ++f)
          for (int s = 0; s < 2; ++s) {
            std::array<Index, 4> q{};
            int k = 0;
            for (int u = 0; u < 2; ++u)
              for (int v = 0; v < 2; ++v) {
                std::array<int, 3> b{0, 0, 0};
                b[f] = s, b[(f + 1) % 3] = u, b[(f + 2) % 3] = v;
                q[size_t(k++)] = conn_(c, corner(b));
              }
            std::sort(q.begin(), q.end());
            faces.insert(q);
          }
    }
    coarse_edges_ = Index(edges.size());
    coarse_faces_ = Index(faces.size());
  }

  // Boundary facets: which face of which coarse cell each one is.
  const Index nf = coarse.num_facets();
  facets_.resize(size_t(nf));
  std::map<std::vector<Index>, std::vector<Index>> by_nodes;
  Index fid = 0;
  for (const auto& b : coarse.facets) {
    if (b.type != facet_type_)
      throw InputError(source + ": /mesh/facets/" + cell_type_name(b.type) + ": expected " +
                       cell_type_name(facet_type_) + " facets on a " + cell_type_name(type_) + " mesh");
    for (Index e = 0; e < b.size(); ++e, ++fid) {
      std::vector<Index> key(b.conn.row(e).data(), b.conn.row(e).data() + b.conn.cols());
      auto& f = facets_[size_t(fid)];
      Eigen::Vector3d o;
      if (dim_ == 2) {
        o = coarse.points.row(key[1]) - coarse.points.row(key[0]);
      } else {
        const Eigen::Vector3d d0 = coarse.points.row(key[2]) - coarse.points.row(key[0]);
        const Eigen::Vector3d d1 = coarse.points.row(key[3]) - coarse.points.row(key[1]);
        o = d0.cross(d1);
      }
      f.orient = {o.x(), o.y(), o.z()};
      std::sort(key.begin(), key.end());
      by_nodes[key].push_back(fid);
    }
  }
  for (Index c = 0; c < n && !by_nodes.empty(); ++c)
    for (int f = 0; f < dim_; ++f)
      for (int s = 0; s < 2; ++s) {
        std::vector<Index> key;
        for (int m = 0; m < (1 << (dim_ - 1)); ++m) {
          std::array<int, 3> b{0, 0, 0};
          b[f] = s;
          int bit = 0;
          for (int o = 0; o < dim_; ++o)
            if (o != f) b[o] = (m >> bit++) & 1;
          key.push_back(conn_(c, corner(b)));
        }
        std::sort(key.begin(), key.end());
        auto it = by_nodes.find(key);
        if (it == by_nodes.end()) continue;
        for (Index id : it->second) {
          auto& fc = facets_[size_t(id)];
          if (fc.cell < 0) fc.cell = c, fc.axis = f, fc.side = s;  // interior facets: the first cell's side
        }
      }
  for (Index id = 0; id < nf; ++id)
    if (facets_[size_t(id)].cell < 0)
      throw InputError(source + ": /mesh/facets: facet " + std::to_string(id) + " is not a face of any cell");
}

RefinementForest::Key RefinementForest::key(Index cell, const std::array<std::int64_t, 3>& p) const {
  Key k;
  std::array<int, 3> fixed{0, 0, 0}, bit{0, 0, 0};
  int nb = 0;
  for (int a = 0; a < dim_; ++a)
    if (p[a] == 0 || p[a] == kN) fixed[a] = 1, bit[a] = p[a] == kN, ++nb;
  const auto id = [&](const std::array<int, 3>& b) { return conn_(cell, corner(b)); };
  if (nb == dim_) {
    k.type = kVertex;
    k.id[0] = id(bit);
  } else if (nb == dim_ - 1) {  // on a coarse edge: canonical direction from the lower node id
    int a = 0;
    while (fixed[a]) ++a;
    std::array<int, 3> b0 = bit, b1 = bit;
    b0[a] = 0, b1[a] = 1;
    Index n0 = id(b0), n1 = id(b1);
    std::int64_t t = p[a];
    if (n0 > n1) std::swap(n0, n1), t = kN - t;
    k.type = kEdge;
    k.id[0] = n0, k.id[1] = n1;
    k.c[0] = t;
  } else if (dim_ == 3 && nb == 1) {  // on a coarse face: origin at the lowest id, u toward the lower neighbour
    int f = 0;
    while (!fixed[f]) ++f;
    const int a = f == 0 ? 1 : 0, b = f == 2 ? 1 : 2;
    Index best = -1;
    std::array<int, 3> ob{};
    for (int u = 0; u < 2; ++u)
      for (int v = 0; v < 2; ++v) {
        std::array<int, 3> c = bit;
        c[a] = u, c[b] = v;
        if (best < 0 || id(c) < best) best = id(c), ob = c;
      }
    std::array<int, 3> ca = ob, cb = ob;
    ca[a] ^= 1, cb[b] ^= 1;
    const std::int64_t da = ob[a] ? kN - p[a] : p[a], db = ob[b] ? kN - p[b] : p[b];
    k.type = kFace;
    k.id[0] = best;
    if (id(ca) < id(cb)) {
      k.id[1] = id(ca), k.id[2] = id(cb), k.c[0] = da, k.c[1] = db;
    } else {
      k.id[1] = id(cb), k.id[2] = id(ca), k.c[0] = db, k.c[1] = da;
    }
  } else {
    k.type = kInterior;
    k.id[0] = cell;
    for (int a = 0; a < dim_; ++a) k.c[a] = p[a];
  }
  return k;
}

std::array<double, 3> RefinementForest::position(Index cell, const std::array<std::int64_t, 3>& p) const {
  std::array<double, 3> xi{0, 0, 0}, x{0, 0, 0};
  for (int a = 0; a < dim_; ++a) xi[a] = double(p[a]) / double(kN);
  for (int m = 0; m < (1 << dim_); ++m) {
    std::array<int, 3> b{m & 1, (m >> 1) & 1, (m >> 2) & 1};
    double w = 1;
    for (int a = 0; a < dim_; ++a) w *= b[a] ? xi[a] : 1 - xi[a];
    if (w == 0) continue;
    const Index n = conn_(cell, corner(b));
    for (int d = 0; d < 3; ++d) x[d] += w * points_(n, d);
  }
  return x;
}

int RefinementForest::finest_level() const {
  int l = 0;
  for (const auto& lf : leaves_) l = std::max(l, lf.level);
  return l;
}

std::vector<Index> RefinementForest::cells_per_level() const {
  std::vector<Index> c(size_t(finest_level() + 1), 0);
  for (const auto& lf : leaves_) ++c[size_t(lf.level)];
  return c;
}

Index RefinementForest::refine(const std::vector<char>& flags) {
  if (flags.size() != leaves_.size()) throw std::invalid_argument("RefinementForest::refine: one flag per leaf");
  std::vector<Leaf> out;
  out.reserve(leaves_.size() + size_t(std::count(flags.begin(), flags.end(), 1)) * ((1u << dim_) - 1));
  Index split = 0;
  for (size_t i = 0; i < leaves_.size(); ++i) {
    const Leaf& lf = leaves_[i];
    if (!flags[i] || lf.level >= kMaxLevel) {
      out.push_back(lf);
      continue;
    }
    ++split;
    for (int m = 0; m < (1 << dim_); ++m) {
      Leaf c = lf;
      c.level = lf.level + 1;
      for (int a = 0; a < dim_; ++a) c.ijk[a] = 2 * lf.ijk[a] + ((m >> a) & 1);
      out.push_back(c);
    }
  }
  leaves_ = std::move(out);
  if (split > 0) balanced_ = false;
  return split;
}

std::vector<Index> RefinementForest::unbalanced_leaves() const {
  // A leaf L of level l has a face/edge neighbour of level >= l + 2 exactly when some leaf has a
  // vertex at one of these points of L's boundary (quarter lattice of L):
  //   - face neighbours: the 4 points (1/4|3/4, 1/4|3/4) of each face (the face centres of the
  //     level-(l+1) cells across the face, vertices of their children once split);
  //   - edge neighbours: the points 1/4, 3/4 of each edge (the midpoints of the edges of the
  //     level-(l+1) cells along it); in 2D these are the face (= edge) probes.
  // Such a point lies in the relative interior of an edge or face of L, so a leaf having it as a
  // vertex lies across that edge/face and is at most width(L)/4 wide.
  const int finest = finest_level();
  std::unordered_set<Key, KeyHash> vertices;
  vertices.reserve(leaves_.size() * 2);
  for (const auto& lf : leaves_) {
    const int sh = kKeyLevel - lf.level;
    for (int m = 0; m < (1 << dim_); ++m) {
      std::array<std::int64_t, 3> p{0, 0, 0};
      for (int a = 0; a < dim_; ++a) p[a] = std::int64_t(lf.ijk[a] + ((m >> a) & 1)) << sh;
      vertices.insert(key(lf.coarse, p));
    }
  }
  std::vector<std::array<int, 3>> probes;
  const int nq = dim_ == 3 ? 5 : 1;
  for (int z = 0; z < nq; ++z)
    for (int y = 0; y < 5; ++y)
      for (int x = 0; x < 5; ++x) {
        const std::array<int, 3> q{x, y, z};
        int on = 0, odd = 0;  // coordinates on the boundary (0 or 4) / odd
        for (int a = 0; a < dim_; ++a) on += q[a] == 0 || q[a] == 4, odd += q[a] % 2;
        const bool face = on == 1 && odd == dim_ - 1;
        const bool edge = dim_ == 3 && on == 2 && odd == 1;
        if (face || edge) probes.push_back(q);
      }
  std::vector<Index> bad;
  for (size_t i = 0; i < leaves_.size(); ++i) {
    const Leaf& lf = leaves_[i];
    if (lf.level + 2 > finest) continue;  // nothing is two levels finer
    const int sh = kKeyLevel - lf.level - 2;
    for (const auto& q : probes) {
      std::array<std::int64_t, 3> p{0, 0, 0};
      for (int a = 0; a < dim_; ++a) p[a] = (std::int64_t(lf.ijk[a]) * 4 + q[a]) << sh;
      if (vertices.count(key(lf.coarse, p))) {
        bad.push_back(Index(i));
        break;
      }
    }
  }
  return bad;
}

Index RefinementForest::balance() {
  Index total = 0;
  for (;;) {
    const std::vector<Index> bad = unbalanced_leaves();
    if (bad.empty()) {
      balanced_ = true;
      return total;
    }
    std::vector<char> flags(leaves_.size(), 0);
    for (Index i : bad) flags[size_t(i)] = 1;
    total += refine(flags);
  }
}

Index RefinementForest::uniform_node_count(int level) const {
  const Index m = (Index(1) << level) - 1;
  Index n = points_.rows() + coarse_edges_ * m;
  if (dim_ == 2) return n + Index(conn_.rows()) * m * m;
  return n + coarse_faces_ * m * m + Index(conn_.rows()) * m * m * m;
}

// The nodes of the refined mesh by key: the coarse points keep their numbers, new nodes follow in
// order of appearance.
struct RefinementForest::NodeTable {
  const RefinementForest& forest;
  std::unordered_map<Key, Index, KeyHash> node;
  std::vector<std::array<double, 3>> pts;

  explicit NodeTable(const RefinementForest& f) : forest(f) {
    node.reserve(f.leaves_.size() * 2 + size_t(f.points_.rows()));
    pts.reserve(node.bucket_count());
    for (Index i = 0; i < f.points_.rows(); ++i) {
      Key k;
      k.type = kVertex;
      k.id[0] = i;
      node.emplace(k, i);
      pts.push_back({f.points_(i, 0), f.points_(i, 1), f.points_(i, 2)});
    }
  }
  // Node number of the point at quarter offsets q of leaf lf (inserted if new and `insert`; -1 if absent).
  Index at(const Leaf& lf, const std::array<int, 3>& q, bool insert) {
    const int sh = kKeyLevel - lf.level - 2;
    std::array<std::int64_t, 3> p{0, 0, 0};
    for (int a = 0; a < forest.dim_; ++a) p[a] = (std::int64_t(lf.ijk[a]) * 4 + q[a]) << sh;
    const Key k = forest.key(lf.coarse, p);
    auto it = node.find(k);
    if (it != node.end()) return it->second;
    if (!insert) return -1;
    const Index id = Index(pts.size());
    node.emplace(k, id);
    pts.push_back(forest.position(lf.coarse, p));
    return id;
  }
};

Mesh RefinementForest::mesh() const {
  // Hanging nodes are found at the edge midpoints / face centres of leaves: only 2:1 balanced
  // forests have no others (deeper ones would leave quarter points unconstrained).
  if (!balanced_) throw std::logic_error("RefinementForest::mesh: call balance() after refine()");
  Mesh out;
  out.dim = dim_;
  NodeTable nodes(*this);  // 1. nodes
  CellBlock cells = refined_cells(nodes);
  out.constraints = hanging_constraints(nodes);
  out.points.resize(Index(nodes.pts.size()), 3);
  for (size_t i = 0; i < nodes.pts.size(); ++i)
    for (int d = 0; d < 3; ++d) out.points(Index(i), d) = nodes.pts[i][size_t(d)];
  out.cells.push_back(std::move(cells));
  out.regions = refined_regions();
  if (!facets_.empty()) refined_facets(nodes, out);
  return out;
}

// 2. Cells: one per leaf, in leaves() order.
CellBlock RefinementForest::refined_cells(NodeTable& nodes) const {
  const int nc = nodes_per_cell(type_);
  CellBlock cells;
  cells.type = type_;
  cells.conn.resize(Index(leaves_.size()), nc);
  for (size_t i = 0; i < leaves_.size(); ++i)
    for (int m = 0; m < nc; ++m) {
      const std::array<int, 3> b{m & 1, (m >> 1) & 1, (m >> 2) & 1};
      cells.conn(Index(i), corner(b)) = nodes.at(leaves_[i], {4 * b[0], 4 * b[1], 4 * b[2]}, true);
    }
  return cells;
}

// 3a. Hanging nodes: an edge midpoint or (3D) face centre of a leaf that is a vertex of another
// leaf; its masters are the corners of that edge/face (2:1 balance: no deeper nesting in one leaf).
std::unordered_map<Index, std::vector<Index>> RefinementForest::hanging_nodes(NodeTable& nodes) const {
  std::unordered_map<Index, std::vector<Index>> hanging;  // node -> direct masters (weights 1/size)
  const int finest = finest_level();
  for (const auto& lf : leaves_) {
    if (lf.level == finest) continue;  // no finer neighbour, nothing hangs on its edges
    auto probe = [&](const std::array<int, 3>& mid, const std::vector<std::array<int, 3>>& corners) {
      const Index h = nodes.at(lf, mid, false);
      if (h < 0 || hanging.count(h)) return;
      std::vector<Index> ms;
      for (const auto& c : corners) ms.push_back(nodes.at(lf, c, false));
      hanging.emplace(h, std::move(ms));
    };
    // Edges: free axis a, the other axes at 0 or 4 quarters.
    for (int a = 0; a < dim_; ++a)
      for (int m = 0; m < (1 << (dim_ - 1)); ++m) {
        std::array<int, 3> q{0, 0, 0};
        int bit = 0;
        for (int o = 0; o < dim_; ++o)
          if (o != a) q[o] = 4 * ((m >> bit++) & 1);
        std::array<int, 3> q0 = q, q1 = q, qm = q;
        q0[a] = 0, q1[a] = 4, qm[a] = 2;
        probe(qm, {q0, q1});
      }
    if (dim_ == 3)
      for (int f = 0; f < 3; ++f)
        for (int s = 0; s < 2; ++s) {
          const int a = f == 0 ? 1 : 0, b = f == 2 ? 1 : 2;
          std::array<int, 3> qm{0, 0, 0};
          qm[f] = 4 * s, qm[a] = 2, qm[b] = 2;
          std::vector<std::array<int, 3>> cs;
          for (int u = 0; u < 2; ++u)
            for (int v = 0; v < 2; ++v) {
              std::array<int, 3> c = qm;
              c[a] = 4 * u, c[b] = 4 * v;
              cs.push_back(c);
            }
          probe(qm, cs);
        }
  }
  return hanging;
}

// 3b. The constraints of the hanging nodes, by ascending node. Chains (a master hanging on a coarser
// leaf) are substituted until only free masters remain.
std::vector<NodeConstraint> RefinementForest::hanging_constraints(NodeTable& nodes) const {
  const std::unordered_map<Index, std::vector<Index>> hanging = hanging_nodes(nodes);
  std::unordered_map<Index, std::map<Index, double>> resolved;
  std::function<const std::map<Index, double>&(Index, int)> expand = [&](Index h, int depth) -> const std::map<Index, double>& {
    auto it = resolved.find(h);
    if (it != resolved.end()) return it->second;
    if (depth > 4 * kMaxLevel) throw std::logic_error("RefinementForest: cyclic hanging-node constraints");
    std::map<Index, double> w;
    const auto& ms = hanging.at(h);
    const double wk = 1.0 / double(ms.size());
    for (Index m : ms) {
      if (!hanging.count(m)) {
        w[m] += wk;
        continue;
      }
      for (const auto& [mm, ww] : expand(m, depth + 1)) w[mm] += wk * ww;
    }
    return resolved.emplace(h, std::move(w)).first->second;
  };
  std::vector<Index> order;
  order.reserve(hanging.size());
  for (const auto& hm : hanging) order.push_back(hm.first);
  std::sort(order.begin(), order.end());
  std::vector<NodeConstraint> out;
  for (Index h : order) {
    const auto& w = expand(h, 0);
    NodeConstraint c;
    c.node = h;
    for (const auto& [m, ww] : w) c.masters.push_back(m), c.weights.push_back(ww);
    out.push_back(std::move(c));
  }
  return out;
}

// 4. Regions: a leaf belongs to its coarse cell's regions.
std::map<std::string, std::vector<Index>> RefinementForest::refined_regions() const {
  std::map<std::string, std::vector<Index>> regions;
  std::vector<std::vector<std::string>> names(size_t(conn_.rows()));
  for (const auto& [name, ids] : regions_) {
    regions[name];
    for (Index c : ids) names[size_t(c)].push_back(name);
  }
  for (size_t i = 0; i < leaves_.size(); ++i)
    for (const auto& name : names[size_t(leaves_[i].coarse)]) regions[name].push_back(Index(i));
  return regions;
}

// 5a. The nodes of the face (axis f, side s) of leaf lf, ordered like coarse facet `id`.
std::array<Index, 4> RefinementForest::leaf_facet(NodeTable& nodes, const Leaf& lf, int f, int s, Index id) const {
  std::array<Index, 4> fn{-1, -1, -1, -1};
  const auto& pts = nodes.pts;
  const auto& o = facets_[size_t(id)].orient;
  if (dim_ == 2) {
    const int a = 1 - f;
    for (int t = 0; t < 2; ++t) {
      std::array<int, 3> q{0, 0, 0};
      q[f] = 4 * s, q[a] = 4 * t;
      fn[size_t(t)] = nodes.at(lf, q, false);
    }
    double dot = 0;
    for (int d = 0; d < 3; ++d) dot += o[d] * (pts[size_t(fn[1])][d] - pts[size_t(fn[0])][d]);
    if (dot < 0) std::swap(fn[0], fn[1]);
  } else {
    const int a = f == 0 ? 1 : 0, b = f == 2 ? 1 : 2;
    const int cyc[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (int t = 0; t < 4; ++t) {
      std::array<int, 3> q{0, 0, 0};
      q[f] = 4 * s, q[a] = 4 * cyc[t][0], q[b] = 4 * cyc[t][1];
      fn[size_t(t)] = nodes.at(lf, q, false);
    }
    Eigen::Vector3d x[4];
    for (int t = 0; t < 4; ++t) x[t] = Eigen::Vector3d(pts[size_t(fn[t])].data());
    const Eigen::Vector3d nrm = (x[2] - x[0]).cross(x[3] - x[1]);
    if (nrm.x() * o[0] + nrm.y() * o[1] + nrm.z() * o[2] < 0) std::swap(fn[1], fn[3]);
  }
  return fn;
}

// 5b. Boundary facets: the leaf faces on each coarse facet, oriented like it, numbered by coarse facet.
void RefinementForest::refined_facets(NodeTable& nodes, Mesh& out) const {
  std::vector<std::vector<std::pair<int, Index>>> on_cell(size_t(conn_.rows()));  // (2*axis+side, facet)
  for (size_t id = 0; id < facets_.size(); ++id)
    on_cell[size_t(facets_[id].cell)].push_back({2 * facets_[id].axis + facets_[id].side, Index(id)});
  const int nfn = nodes_per_cell(facet_type_);
  std::vector<std::vector<std::array<Index, 4>>> sub(facets_.size());
  for (const auto& lf : leaves_) {
    const auto& list = on_cell[size_t(lf.coarse)];
    if (list.empty()) continue;
    const std::int32_t last = (std::int32_t(1) << lf.level) - 1;
    for (const auto& [fs, id] : list) {
      const int f = fs / 2, s = fs % 2;
      if (lf.ijk[f] != (s ? last : 0)) continue;
      sub[size_t(id)].push_back(leaf_facet(nodes, lf, f, s, id));
    }
  }
  CellBlock fb;
  fb.type = facet_type_;
  Index total = 0;
  for (const auto& s : sub) total += Index(s.size());
  fb.conn.resize(total, nfn);
  std::vector<Index> first(sub.size() + 1, 0);
  Index r = 0;
  for (size_t id = 0; id < sub.size(); ++id) {
    first[id] = r;
    for (const auto& fn : sub[id]) {
      for (int t = 0; t < nfn; ++t) fb.conn(r, t) = fn[size_t(t)];
      ++r;
    }
  }
  first[sub.size()] = r;
  out.facets.push_back(std::move(fb));
  for (const auto& [name, ids] : boundaries_) {
    std::vector<Index> refined;
    for (Index id : ids)
      for (Index k = first[size_t(id)]; k < first[size_t(id) + 1]; ++k) refined.push_back(k);
    std::sort(refined.begin(), refined.end());
    out.boundaries[name] = std::move(refined);
  }
}

}  // namespace fracfsi
