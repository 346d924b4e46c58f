// Heightfields z = f(x, y) on a regular node grid, sampled piecewise linearly, and their
// construction from scattered points or a triangulated surface (docs/geometry.md, "Inputs").
#pragma once

#include <array>
#include <string>
#include <vector>

namespace fracfsi::rough {

// Values at nodes (x0 + i dx, y0 + j dy), stored at i + nx * j.
struct Heightfield {
  int nx = 0, ny = 0;
  double x0 = 0, y0 = 0, dx = 0, dy = 0;
  std::vector<double> z;
  std::string source;  // file (and surface) it came from, for messages
  std::string note;    // how it was built when not read as a grid (for the provenance)

  double x(int i) const { return x0 + i * dx; }
  double y(int j) const { return y0 + j * dy; }
  double x1() const { return x0 + (nx - 1) * dx; }
  double y1() const { return y0 + (ny - 1) * dy; }
  double at(int i, int j) const { return z[i + std::size_t(nx) * j]; }
  // Piecewise linear on the grid triangles (diagonal from node (i,j) to (i+1,j+1)); a sample at a
  // node is the node value exactly. Points outside the grid (beyond a 1e-9 relative tolerance)
  // throw InputError.
  double sample(double x, double y) const;
  bool covers(double xa, double ya, double xb, double yb) const;
};

// Scattered (x, y, z) points: if they form a complete regular grid (in any order), that grid;
// otherwise a Delaunay triangulation (CGAL) sampled on a grid of about the same point density.
Heightfield heightfield_from_points(const std::vector<std::array<double, 3>>& pts, const std::string& source);

// A triangulated surface that is a graph over (x, y) (no overhangs), sampled on a grid whose
// spacing is the median edge length projected onto the plane.
Heightfield heightfield_from_triangles(const std::vector<std::array<double, 3>>& pts,
                                       const std::vector<std::array<long, 3>>& tris, const std::string& source);

}  // namespace fracfsi::rough
