#include "solidgeo/body.hpp"

#include <cmath>
#include <cstdio>

#include "base/error.hpp"

#ifdef FRACFSI_HAVE_CGAL
#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_mesh_processing/intersection.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#endif

namespace fracfsi::solid {

double polygon_area(const LabeledPolygon& p) {
  double a = 0;
  for (std::size_t k = 0; k < p.v.size(); ++k) {
    const P2 &u = p.v[k], &w = p.v[(k + 1) % p.v.size()];
    a += u[0] * w[1] - w[0] * u[1];
  }
  return 0.5 * a;
}

double surface_volume(const BodySurface& s) {
  double v = 0;
  for (const auto& t : s.tris) {
    const P3 &a = s.points[t[0]], &b = s.points[t[1]], &c = s.points[t[2]];
    v += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return v / 6.0;
}

std::string check_line(const BodyCheck& c, int dim) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s %.6g %s", dim == 2 ? "area" : "volume", c.measure, dim == 2 ? "m^2" : "m^3");
  std::string s = "body " + c.name + ": ";
  if (!c.problem.empty()) return s + c.problem;
  return s + (dim == 2 ? "simple, counter-clockwise; " : "closed, outward, no self-intersection; ") + buf;
}

void require_valid(const BodyCheck& c) {
  if (!c.problem.empty()) throw SolverError("body '" + c.name + "': " + c.problem);
}

#ifdef FRACFSI_HAVE_CGAL

namespace {
using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;
using SM = CGAL::Surface_mesh<Epick::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

template <class K>
CGAL::Polygon_2<K> to_cgal(const LabeledPolygon& p) {
  CGAL::Polygon_2<K> q;
  for (const auto& v : p.v) q.push_back(typename K::Point_2(v[0], v[1]));
  return q;
}

// Builds the halfedge mesh; returns false (with a reason) if the triangles are not a manifold.
bool to_surface_mesh(const BodySurface& s, SM& m, std::string& why) {
  std::vector<SM::Vertex_index> vs;
  vs.reserve(s.points.size());
  for (const auto& p : s.points) vs.push_back(m.add_vertex(Epick::Point_3(p[0], p[1], p[2])));
  for (std::size_t t = 0; t < s.tris.size(); ++t) {
    const auto& tri = s.tris[t];
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
      why = "triangle " + std::to_string(t) + " repeats a vertex";
      return false;
    }
    if (m.add_face(vs[tri[0]], vs[tri[1]], vs[tri[2]]) == SM::null_face()) {
      why = "triangle " + std::to_string(t) + " (" + s.labels[s.label[t]] +
            ") makes the surface non-manifold or inconsistently oriented";
      return false;
    }
  }
  return true;
}
}  // namespace

BodyCheck check_polygon(const LabeledPolygon& p) {
  BodyCheck c;
  c.name = p.name;
  const auto q = to_cgal<Epick>(p);
  c.simple = q.is_simple();
  c.closed = p.v.size() >= 3;
  c.outward = c.simple && q.orientation() == CGAL::COUNTERCLOCKWISE;
  c.self_intersecting = !c.simple;
  c.measure = polygon_area(p);
  if (!c.closed) c.problem = "polygon with fewer than 3 vertices";
  else if (!c.simple) c.problem = "polygon is not simple (self-intersecting)";
  else if (!c.outward) c.problem = "polygon is not counter-clockwise";
  return c;
}

std::vector<std::pair<std::string, std::string>> intersecting_polygons(const std::vector<LabeledPolygon>& ps) {
  std::vector<std::pair<std::string, std::string>> out;
  std::vector<CGAL::Polygon_2<Epeck>> qs;
  for (const auto& p : ps) qs.push_back(to_cgal<Epeck>(p));
  for (std::size_t a = 0; a < qs.size(); ++a)
    for (std::size_t b = a + 1; b < qs.size(); ++b)
      if (CGAL::do_intersect(qs[a], qs[b])) out.emplace_back(ps[a].name, ps[b].name);
  return out;
}

BodyCheck check_surface(const BodySurface& s) {
  BodyCheck c;
  c.name = s.name;
  SM m;
  std::string why;
  if (!to_surface_mesh(s, m, why)) {
    c.problem = why;
    return c;
  }
  c.closed = CGAL::is_closed(m);
  if (!c.closed) {
    c.problem = "boundary triangulation is not closed";
    return c;
  }
  c.outward = PMP::is_outward_oriented(m);
  c.self_intersecting = PMP::does_self_intersect(m);
  c.simple = !c.self_intersecting;
  c.measure = PMP::volume(m);
  if (!c.outward) c.problem = "boundary triangulation is not outward oriented";
  else if (c.self_intersecting) c.problem = "boundary triangulation intersects itself";
  else if (!(c.measure > 0)) c.problem = "non-positive volume";
  return c;
}

std::vector<std::pair<std::string, std::string>> intersecting_surfaces(const std::vector<BodySurface>& ss) {
  std::vector<std::pair<std::string, std::string>> out;
  std::vector<SM> ms(ss.size());
  std::string why;
  for (std::size_t k = 0; k < ss.size(); ++k)
    if (!to_surface_mesh(ss[k], ms[k], why)) throw SolverError("body '" + ss[k].name + "': " + why);
  for (std::size_t a = 0; a < ms.size(); ++a)
    for (std::size_t b = a + 1; b < ms.size(); ++b)
      if (PMP::do_intersect(ms[a], ms[b])) out.emplace_back(ss[a].name, ss[b].name);
  return out;
}

#else  // without CGAL: the same checks are not available; say so rather than pretend

BodyCheck check_polygon(const LabeledPolygon& p) {
  BodyCheck c;
  c.name = p.name;
  c.measure = polygon_area(p);
  c.problem = "CGAL not found at build time: cannot check the body";
  return c;
}
std::vector<std::pair<std::string, std::string>> intersecting_polygons(const std::vector<LabeledPolygon>&) { return {}; }
BodyCheck check_surface(const BodySurface& s) {
  BodyCheck c;
  c.name = s.name;
  c.measure = surface_volume(s);
  c.problem = "CGAL not found at build time: cannot check the body";
  return c;
}
std::vector<std::pair<std::string, std::string>> intersecting_surfaces(const std::vector<BodySurface>&) { return {}; }

#endif

}  // namespace fracfsi::solid
