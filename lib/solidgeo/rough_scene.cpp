#include "solidgeo/rough_scene.hpp"

#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include "base/error.hpp"

namespace fracfsi::solid {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string mm(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g mm", 1e3 * x);
  return b;
}

void require_cover(const rough::Heightfield& h, double xa, double ya, double xb, double yb) {
  if (!h.covers(xa, ya, xb, yb))
    throw InputError(h.source + ": the surface spans x in [" + mm(h.x0) + ", " + mm(h.x1()) + "], y in [" + mm(h.y0) +
                     ", " + mm(h.y1()) + "] but the scene needs x in [" + mm(xa) + ", " + mm(xb) + "], y in [" + mm(ya) +
                     ", " + mm(yb) + "] (see --size and --surface-origin)");
}

// Integral over the face grid cells [i0, i1) x [0, ny) of the piecewise linear interpolant of
// v (on the triangles (00,10,11), (00,11,01)): per cell dx dy (2 v00 + v10 + 2 v11 + v01) / 6.
double grid_integral(const RoughLayout& L, const std::vector<double>& v, int i0, int i1) {
  double s = 0;
  for (int j = 0; j < L.ny; ++j)
    for (int i = i0; i < i1; ++i) {
      const double dx = L.xs[i + 1] - L.xs[i], dy = L.ys[j + 1] - L.ys[j];
      s += dx * dy / 6.0 *
           (2 * v[L.node(i, j)] + v[L.node(i + 1, j)] + 2 * v[L.node(i + 1, j + 1)] + v[L.node(i, j + 1)]);
    }
  return s;
}

}  // namespace

RoughLayout rough_layout(const RoughSceneParams& p, const std::vector<rough::FracturePair>& fr) {
  if (fr.empty()) throw UsageError("scene rough3: give the main fracture surfaces (synth-fracture output) as input");
  if (fr.size() > 3) throw UsageError("scene rough3: at most 3 fractures (main, upper branch, lower branch)");
  if (!(p.lx > 0 && p.ly > 0 && p.lz > 0)) throw UsageError("option '--size': lengths must be positive");
  const double hf = p.sizes.h_fracture;
  RoughLayout L;
  L.nx = std::max(2, int(std::lround(p.lx / hf)));
  L.ny = std::max(2, int(std::lround(p.ly / hf)));
  if (double(L.nx + 1) * (L.ny + 1) > 2e7) throw UsageError("option '--h-fracture': face grid too fine (> 2e7 nodes)");
  for (int i = 0; i <= L.nx; ++i) L.xs.push_back(i == L.nx ? p.lx : p.lx * i / L.nx);
  for (int j = 0; j <= L.ny; ++j) L.ys.push_back(j == L.ny ? p.ly : p.ly * j / L.ny);
  L.x_intersection = p.x_intersection < 0 ? 0.4 * p.lx : p.x_intersection;
  L.tip_thickness = p.tip_thickness < 0 ? 2 * hf : p.tip_thickness;
  const double xi = L.x_intersection;
  if (!(xi > 2 * hf && xi < p.lx - hf)) throw UsageError("option '--intersection-x': must lie inside the box, got " + mm(xi));
  if (!(p.angle_upper > 0 && p.angle_upper < 60 && p.angle_lower > 0 && p.angle_lower < 60))
    throw UsageError("option '--branch-angles': angles must lie in (0, 60) degrees");
  if (!(p.min_aperture > 0)) throw UsageError("option '--min-aperture': must be positive");
  const double tu = std::tan(p.angle_upper * kPi / 180), tl = std::tan(p.angle_lower * kPi / 180);
  const double zc = 0.5 * p.lz, amin = p.min_aperture;

  const rough::FracturePair& main = fr[0];
  const rough::FracturePair& up = fr.size() > 1 ? fr[1] : fr[0];
  const rough::FracturePair& lo = fr.size() > 2 ? fr[2] : (fr.size() > 1 ? fr[1] : fr[0]);
  if (fr.size() == 1)
    L.notes.push_back("branches: no branch fractures given, both reuse the main fracture's aperture field");
  else if (fr.size() == 2)
    L.notes.push_back("branches: one branch fracture given, used for both branches");
  const double ox = p.origin_given ? p.origin[0] : main.upper.x0, oy = p.origin_given ? p.origin[1] : main.upper.y0;
  for (const auto* f : {&main, &up, &lo}) {
    require_cover(f->upper, ox, oy, ox + p.lx, oy + p.ly);
    require_cover(f->lower, ox, oy, ox + p.lx, oy + p.ly);
  }
  const std::size_t n = std::size_t(L.nx + 1) * (L.ny + 1);
  L.T.resize(n), L.B.resize(n), L.Wu.resize(n), L.Wl.resize(n);
  std::vector<double> a1(n), a2(n);  // branch apertures before raising them to a_min
  for (int j = 0; j <= L.ny; ++j)
    for (int i = 0; i <= L.nx; ++i) {
      const double x = L.xs[i], X = ox + x, Y = oy + L.ys[j];
      const double U = main.upper.sample(X, Y), Lo = main.lower.sample(X, Y);
      const double cu = zc + std::max(0.0, xi - x) * tu, cl = zc - std::max(0.0, xi - x) * tl;
      const std::size_t k = L.node(i, j);
      if ((cu + U) - (cl + Lo) >= amin) {
        L.T[k] = cu + U, L.B[k] = cl + Lo;
      } else {  // contact: open symmetrically to a_min
        const double mid = 0.5 * ((cu + U) + (cl + Lo));
        L.T[k] = mid + 0.5 * amin, L.B[k] = mid - 0.5 * amin;
        ++L.lifted[0];
      }
      a1[k] = up.upper.sample(X, Y) - up.lower.sample(X, Y);
      a2[k] = lo.upper.sample(X, Y) - lo.lower.sample(X, Y);
      L.Wu[k] = L.T[k] - std::max(a1[k], amin);
      L.Wl[k] = L.B[k] + std::max(a2[k], amin);
    }
  // Bodies must keep some thickness: the top and bottom bodies everywhere, the wedge up to its tip.
  double top_min = 1e300, bot_min = 1e300;
  for (std::size_t k = 0; k < n; ++k) top_min = std::min(top_min, p.lz - L.T[k]), bot_min = std::min(bot_min, L.B[k]);
  if (top_min < hf || bot_min < hf)
    throw UsageError("scene rough3: the " + std::string(top_min < hf ? "top" : "bottom") + " body is thinner than " +
                     mm(hf) + " (" + mm(std::min(top_min, bot_min)) + "): reduce '--branch-angles' or the roughness, or "
                     "enlarge the box height in '--size'");
  int itip = -1;
  for (int i = 0; i <= L.nx && L.xs[i] <= xi + 1e-12; ++i) {
    double th = 1e300;
    for (int j = 0; j <= L.ny; ++j) th = std::min(th, L.Wu[L.node(i, j)] - L.Wl[L.node(i, j)]);
    if (th < L.tip_thickness) break;
    itip = i;
  }
  if (itip < 1)
    throw UsageError("scene rough3: the wedge is thinner than the tip thickness " + mm(L.tip_thickness) +
                     " already at x = " + mm(L.xs[std::max(itip, 0)]) +
                     ": increase '--branch-angles' or '--intersection-x', or reduce the apertures");
  L.itip = itip;
  L.x_tip = L.xs[itip];
  for (int j = 0; j <= L.ny; ++j)
    for (int i = 0; i <= itip; ++i) {
      if (a1[L.node(i, j)] < amin) ++L.lifted[1];
      if (a2[L.node(i, j)] < amin) ++L.lifted[2];
    }
  if (L.lifted[0] || L.lifted[1] || L.lifted[2])
    L.notes.push_back("contact: gap raised to --min-aperture " + mm(amin) + " at " + std::to_string(L.lifted[0]) +
                      " main, " + std::to_string(L.lifted[1]) + " upper-branch and " + std::to_string(L.lifted[2]) +
                      " lower-branch face-grid nodes");
  std::vector<double> top(n), th(n);
  for (std::size_t k = 0; k < n; ++k) top[k] = p.lz - L.T[k], th[k] = L.Wu[k] - L.Wl[k];
  L.volumes[0] = grid_integral(L, top, 0, L.nx);
  L.volumes[1] = grid_integral(L, th, 0, L.itip);
  L.volumes[2] = grid_integral(L, L.B, 0, L.nx);
  L.void_volume = p.lx * p.ly * p.lz - L.volumes[0] - L.volumes[1] - L.volumes[2];
  return L;
}

// ------------------------------------------------------------------------------------------------
// Boundary triangulations of the z-monotone blocks: stage 1 (flat faces, gmsh) + rough faces.

namespace {

struct FaceDef {
  bool rough = false;
  double z = 0;                          // flat
  const std::vector<double>* h = nullptr;  // rough: heights on the face grid
  std::string name;
};

struct BlockDef {
  std::string name;
  int ia = 0, ib = 0;
  FaceDef face[2];                  // 0: lower (outward -z), 1: upper (outward +z)
  std::array<std::string, 4> side;  // y = 0, x = x(ib), y = ly, x = x(ia)
};

struct BlockGeo {
  std::map<std::size_t, int> ring[2];     // face grid node -> geo point (rough faces)
  std::array<int, 4> corner[2];           // geo points of the corners c0..c3
  std::array<std::vector<int>, 4> chain[2];  // lines of side k, oriented c_k -> c_k+1
  std::array<int, 4> vertical{};          // line lower corner k -> upper corner k
  std::array<int, 4> side_surface{};
  int flat_surface[2] = {-1, -1};
};

// Face grid nodes along side k of the block, from corner k to corner k+1.
std::vector<std::pair<int, int>> side_nodes(const BlockDef& b, int ny, int k) {
  std::vector<std::pair<int, int>> v;
  switch (k) {
    case 0: for (int i = b.ia; i <= b.ib; ++i) v.push_back({i, 0}); break;
    case 1: for (int j = 0; j <= ny; ++j) v.push_back({b.ib, j}); break;
    case 2: for (int i = b.ib; i >= b.ia; --i) v.push_back({i, ny}); break;
    default: for (int j = ny; j >= 0; --j) v.push_back({b.ia, j}); break;
  }
  return v;
}

const double kSideNormal[4][3] = {{0, -1, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}};

// The three z-monotone blocks: top body, wedge, bottom body.
std::vector<BlockDef> block_definitions(const RoughLayout& L, const RoughSceneParams& p) {
  std::vector<BlockDef> blocks(3);
  blocks[0].name = "top_body", blocks[0].ia = 0, blocks[0].ib = L.nx;
  blocks[0].face[0] = {true, 0, &L.T, "top_body_fracture"};
  blocks[0].face[1] = {false, p.lz, nullptr, "top"};
  blocks[0].side = {"front", "right", "back", "left"};
  blocks[1].name = "wedge", blocks[1].ia = 0, blocks[1].ib = L.itip;
  blocks[1].face[0] = {true, 0, &L.Wl, "wedge_lower_fracture"};
  blocks[1].face[1] = {true, 0, &L.Wu, "wedge_upper_fracture"};
  blocks[1].side = {"front", "wedge_tip", "back", "left"};
  blocks[2].name = "bottom_body", blocks[2].ia = 0, blocks[2].ib = L.nx;
  blocks[2].face[0] = {false, 0, nullptr, "bottom"};
  blocks[2].face[1] = {true, 0, &L.B, "bottom_body_fracture"};
  blocks[2].side = {"front", "right", "back", "left"};
  return blocks;
}

// Stage 1 for face f of a block: its corner points and side chains (rough faces: chains of
// 1-element lines through the grid nodes), and a plane surface if the face is flat.
void add_face_geometry(const BlockDef& B, int f, const RoughLayout& L, double lc, BlockGeo& g,
                       std::vector<int>& ring_points) {
  namespace geo = gmsh::model::geo;
  const FaceDef& F = B.face[f];
  auto point = [&](int i, int j) {
    const std::size_t k = L.node(i, j);
    if (F.rough) {
      auto it = g.ring[f].find(k);
      if (it != g.ring[f].end()) return it->second;
      const int t = geo::addPoint(L.xs[i], L.ys[j], (*F.h)[k], lc);
      g.ring[f][k] = t;
      ring_points.push_back(t);
      return t;
    }
    return geo::addPoint(L.xs[i], L.ys[j], F.z, lc);
  };
  const std::pair<int, int> cs[4] = {{B.ia, 0}, {B.ib, 0}, {B.ib, L.ny}, {B.ia, L.ny}};
  for (int c = 0; c < 4; ++c) g.corner[f][c] = point(cs[c].first, cs[c].second);
  for (int k = 0; k < 4; ++k) {
    if (F.rough) {
      const auto nodes = side_nodes(B, L.ny, k);
      for (std::size_t q = 0; q + 1 < nodes.size(); ++q) {
        const int l = geo::addLine(point(nodes[q].first, nodes[q].second), point(nodes[q + 1].first, nodes[q + 1].second));
        geo::mesh::setTransfiniteCurve(l, 2);
        g.chain[f][k].push_back(l);
      }
    } else {
      g.chain[f][k].push_back(geo::addLine(g.corner[f][k], g.corner[f][(k + 1) % 4]));
    }
  }
  if (!F.rough) {
    std::vector<int> loop;
    for (int k = 0; k < 4; ++k) loop.push_back(g.chain[f][k][0]);
    g.flat_surface[f] = geo::addPlaneSurface({geo::addCurveLoop(loop)});
  }
}

// Stage 1 for a block: both faces, the vertical edges and the four side surfaces.
void add_block_geometry(const BlockDef& B, const RoughLayout& L, double lc, BlockGeo& g, std::vector<int>& ring_points) {
  namespace geo = gmsh::model::geo;
  for (int f = 0; f < 2; ++f) add_face_geometry(B, f, L, lc, g, ring_points);
  for (int c = 0; c < 4; ++c) g.vertical[c] = geo::addLine(g.corner[0][c], g.corner[1][c]);
  for (int k = 0; k < 4; ++k) {
    std::vector<int> loop(g.chain[0][k].begin(), g.chain[0][k].end());
    loop.push_back(g.vertical[(k + 1) % 4]);
    for (auto it = g.chain[1][k].rbegin(); it != g.chain[1][k].rend(); ++it) loop.push_back(-*it);
    loop.push_back(-g.vertical[k]);
    g.side_surface[k] = geo::addPlaneSurface({geo::addCurveLoop(loop)});
  }
}

// The nodes of gmsh's surface mesh (stage 1), by tag.
struct GmshNodes {
  std::vector<std::size_t> tags;
  std::vector<double> xyz;
  std::unordered_map<std::size_t, std::size_t> pos;

  GmshNodes() {
    std::vector<double> par;
    gmsh::model::mesh::getNodes(tags, xyz, par, -1, -1, false, false);
    for (std::size_t k = 0; k < tags.size(); ++k) pos[tags[k]] = k;
  }
  static std::size_t node_of_point(int point_tag) {
    std::vector<std::size_t> t;
    std::vector<double> c, pc;
    gmsh::model::mesh::getNodes(t, c, pc, 0, point_tag, false, false);
    if (t.size() != 1) throw SolverError("gmsh: geometry point without its mesh node");
    return t[0];
  }
};

// Stage 2: one body's closed, outward triangulation from its rough face grids and gmsh's flat
// and side faces.
class BodySurfaceBuilder {
 public:
  BodySurfaceBuilder(const BlockDef& B, const BlockGeo& g, const RoughLayout& L, const GmshNodes& nodes)
      : B_(B), g_(g), L_(L), nodes_(nodes) {
    s_.name = B.name;
  }

  BodySurface build() {
    for (int f = 0; f < 2; ++f)
      if (B_.face[f].rough) add_grid_points(f);
    // rough faces first (they own their nodes in the volume mesher)
    for (int f = 0; f < 2; ++f)
      if (B_.face[f].rough) add_rough_triangles(f);
    const double down[3] = {0, 0, -1}, upn[3] = {0, 0, 1};
    for (int f = 0; f < 2; ++f)
      if (!B_.face[f].rough) add_gmsh_surface(g_.flat_surface[f], f == 0 ? down : upn, add_label(B_.face[f].name, false));
    for (int k = 0; k < 4; ++k) add_gmsh_surface(g_.side_surface[k], kSideNormal[k], add_label(B_.side[k], false));
    return std::move(s_);
  }

 private:
  void add_grid_points(int f) {
    const FaceDef& F = B_.face[f];
    for (int j = 0; j <= L_.ny; ++j)
      for (int i = B_.ia; i <= B_.ib; ++i) {
        const std::size_t k = L_.node(i, j);
        grid_index_[{f, k}] = Index(s_.points.size());
        s_.points.push_back({L_.xs[i], L_.ys[j], (*F.h)[k]});
      }
    for (const auto& [k, pt] : g_.ring[f]) gmsh_index_[GmshNodes::node_of_point(pt)] = grid_index_.at({f, k});
  }

  Index index_of(std::size_t tag) {
    auto it = gmsh_index_.find(tag);
    if (it != gmsh_index_.end()) return it->second;
    const std::size_t k = nodes_.pos.at(tag);
    const Index id = Index(s_.points.size());
    s_.points.push_back({nodes_.xyz[3 * k], nodes_.xyz[3 * k + 1], nodes_.xyz[3 * k + 2]});
    gmsh_index_[tag] = id;
    return id;
  }

  int add_label(const std::string& name, bool refine) {
    s_.labels.push_back(name);
    s_.refine_toward.push_back(refine);
    return int(s_.labels.size() - 1);
  }

  // gmsh's triangles of a surface, turned to the outward normal.
  void add_gmsh_surface(int surf, const double* normal, int label) {
    std::vector<std::size_t> et, nt;
    gmsh::model::mesh::getElementsByType(2, et, nt, surf);
    if (et.empty()) throw SolverError("gmsh: no triangles on a face of body '" + B_.name + "'");
    for (std::size_t e = 0; e < et.size(); ++e) {
      std::array<Index, 3> t{index_of(nt[3 * e]), index_of(nt[3 * e + 1]), index_of(nt[3 * e + 2])};
      const P3 &a = s_.points[t[0]], &c1 = s_.points[t[1]], &c2 = s_.points[t[2]];
      const double u[3] = {c1[0] - a[0], c1[1] - a[1], c1[2] - a[2]}, v[3] = {c2[0] - a[0], c2[1] - a[1], c2[2] - a[2]};
      const double nrm[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
      if (nrm[0] * normal[0] + nrm[1] * normal[1] + nrm[2] * normal[2] < 0) std::swap(t[1], t[2]);
      s_.tris.push_back(t);
      s_.label.push_back(label);
    }
  }

  // Two triangles per grid cell of a rough face, outward (-z for the lower face, +z the upper).
  void add_rough_triangles(int f) {
    const int lab = add_label(B_.face[f].name, true);
    for (int j = 0; j < L_.ny; ++j)
      for (int i = B_.ia; i < B_.ib; ++i) {
        const Index n00 = grid_index_.at({f, L_.node(i, j)}), n10 = grid_index_.at({f, L_.node(i + 1, j)});
        const Index n11 = grid_index_.at({f, L_.node(i + 1, j + 1)}), n01 = grid_index_.at({f, L_.node(i, j + 1)});
        if (f == 1) {  // upper face, outward +z: counter-clockwise seen from above
          s_.tris.push_back({n00, n10, n11}), s_.tris.push_back({n00, n11, n01});
        } else {
          s_.tris.push_back({n00, n11, n10}), s_.tris.push_back({n00, n01, n11});
        }
        s_.label.push_back(lab), s_.label.push_back(lab);
      }
  }

  const BlockDef& B_;
  const BlockGeo& g_;
  const RoughLayout& L_;
  const GmshNodes& nodes_;
  BodySurface s_;
  std::unordered_map<std::size_t, Index> gmsh_index_;  // gmsh node tag -> point
  std::map<std::pair<int, std::size_t>, Index> grid_index_;  // (face, grid node) -> point
};

}  // namespace

std::vector<BodySurface> rough_body_surfaces(GmshSession& session, const RoughLayout& L, const RoughSceneParams& p) {
  const std::vector<BlockDef> blocks = block_definitions(L, p);
  // Stage 1: flat faces with gmsh's built-in kernel; rough-face edges are chains of 1-element lines.
  session.new_model("rough3_faces");
  std::vector<BlockGeo> g(blocks.size());
  std::vector<int> ring_points;
  for (std::size_t b = 0; b < blocks.size(); ++b) add_block_geometry(blocks[b], L, p.sizes.h_far, g[b], ring_points);
  gmsh::model::geo::synchronize();
  const double extent = std::max({p.lx, p.ly, p.lz});
  set_size_field(ring_points, {}, {}, int(extent / p.sizes.h_fracture) + 1, p.sizes);
  session.generate(2, "the flat faces of the rough3 bodies");
  const GmshNodes nodes;
  // Stage 2: assemble each body's closed, outward triangulation.
  std::vector<BodySurface> out;
  for (std::size_t b = 0; b < blocks.size(); ++b) out.push_back(BodySurfaceBuilder(blocks[b], g[b], L, nodes).build());
  return out;
}

// ------------------------------------------------------------------------------------------------
// Stage 3: tetrahedra inside the closed triangulations (kept as they are).

Mesh mesh_body_surfaces(GmshSession& session, const std::vector<BodySurface>& bodies, const SizeSpec& sizes) {
  namespace geo = gmsh::model::geo;
  session.new_model("bodies");
  std::size_t node_offset = 0, elem_tag = 1;
  int surf_tag = 1;
  std::vector<EntityNames> cells, facets;
  std::vector<int> refine;
  double extent = 0;
  for (const auto& s : bodies) {
    // labels in order: refined faces first, so that their surfaces own the shared nodes
    std::vector<int> order(s.labels.size());
    for (std::size_t l = 0; l < order.size(); ++l) order[l] = int(l);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return s.refine_toward[a] > s.refine_toward[b]; });
    std::vector<int> tag_of_label(s.labels.size(), -1);
    for (int l : order) tag_of_label[l] = surf_tag++;
    std::vector<int> owner(s.points.size(), -1);
    for (int l : order)
      for (std::size_t t = 0; t < s.tris.size(); ++t)
        if (s.label[t] == l)
          for (Index v : s.tris[t])
            if (owner[v] < 0) owner[v] = tag_of_label[l];
    std::vector<int> surfs;
    for (int l : order) {
      const int tag = tag_of_label[l];
      gmsh::model::addDiscreteEntity(2, tag);
      std::vector<std::size_t> nt;
      std::vector<double> xyz;
      for (std::size_t v = 0; v < s.points.size(); ++v)
        if (owner[v] == tag) {
          nt.push_back(node_offset + v + 1);
          xyz.insert(xyz.end(), s.points[v].begin(), s.points[v].end());
          for (int c = 0; c < 3; ++c) extent = std::max(extent, std::fabs(s.points[v][c]));
        }
      if (!nt.empty()) gmsh::model::mesh::addNodes(2, tag, nt, xyz);
      std::vector<std::size_t> et, en;
      for (std::size_t t = 0; t < s.tris.size(); ++t)
        if (s.label[t] == l) {
          et.push_back(elem_tag++);
          for (Index v : s.tris[t]) en.push_back(node_offset + std::size_t(v) + 1);
        }
      if (et.empty()) throw SolverError("body '" + s.name + "': boundary '" + s.labels[l] + "' has no triangles");
      gmsh::model::mesh::addElementsByType(tag, 2, et, en);
      surfs.push_back(tag);
      facets.push_back({tag, {s.labels[l]}});
      if (s.refine_toward[l]) refine.push_back(tag);
    }
    const int loop = geo::addSurfaceLoop(surfs);
    const int vol = geo::addVolume({loop});
    cells.push_back({vol, {s.name}});
    node_offset += s.points.size();
  }
  geo::synchronize();
  set_size_field({}, {}, refine, int(extent / sizes.h_fracture) + 1, sizes);
  session.generate(3, "the body volumes");
  return extract_mesh(3, cells, facets);
}

BodySurface region_boundary(const Mesh& m, const std::string& region) {
  BodySurface s;
  s.name = region;
  auto it = m.regions.find(region);
  if (it == m.regions.end()) return s;
  // facet names by sorted node key
  std::map<std::array<Index, 3>, std::string> names;
  for (const auto& [name, ids] : m.boundaries)
    for (Index f : ids) {
      const auto [blk, row] = m.locate_facet(f);
      const auto& c = m.facets[blk].conn;
      if (c.cols() != 3) continue;
      std::array<Index, 3> k{c(row, 0), c(row, 1), c(row, 2)};
      std::sort(k.begin(), k.end());
      names.emplace(k, name);
    }
  static const int kFaces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};  // outward for a positive tet
  std::map<std::array<Index, 3>, std::pair<int, std::array<Index, 3>>> count;
  for (Index id : it->second) {
    const auto [blk, row] = m.locate_cell(id);
    const auto& c = m.cells[blk].conn;
    if (c.cols() != 4) continue;
    for (const auto& fc : kFaces) {
      std::array<Index, 3> t{c(row, fc[0]), c(row, fc[1]), c(row, fc[2])}, k = t;
      std::sort(k.begin(), k.end());
      auto& e = count[k];
      if (e.first++ == 0) e.second = t;
    }
  }
  std::unordered_map<Index, Index> local;
  std::map<std::string, int> label_of;
  for (const auto& [k, e] : count) {
    if (e.first != 1) continue;
    std::array<Index, 3> t;
    for (int a = 0; a < 3; ++a) {
      auto [pos, fresh] = local.emplace(e.second[a], Index(s.points.size()));
      if (fresh) s.points.push_back({m.points(e.second[a], 0), m.points(e.second[a], 1), m.points(e.second[a], 2)});
      t[a] = pos->second;
    }
    auto nm = names.find(k);
    const std::string name = nm == names.end() ? std::string() : nm->second;
    auto [lp, fresh] = label_of.emplace(name, int(s.labels.size()));
    if (fresh) s.labels.push_back(name), s.refine_toward.push_back(false);
    s.tris.push_back(t);
    s.label.push_back(lp->second);
  }
  return s;
}

}  // namespace fracfsi::solid
