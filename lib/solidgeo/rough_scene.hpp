// The rough three-body intersection scene of von Planta et al. (Sec. "Intersecting fracture with
// rough surface topology"): top body, wedge and bottom body in the box [0,LX]x[0,LY]x[0,LZ]; a long
// main fracture (mid-plane z = LZ/2) on the right, x >= XI, and two short branch fractures on the
// left whose mid-planes rise and fall from the intersection line x = XI at the branch angles.
//
// Every fracture face is a heightfield z = f(x, y) on one face grid (spacing ~ h_fracture, nodes on
// x = 0, LX and y = 0, LY), piecewise linear on the grid triangles (diagonal (i,j)-(i+1,j+1)):
//   T  = c_u(x) + U            top body's lower face        c_u = LZ/2 + max(0, XI - x) tan(a_up)
//   B  = c_l(x) + L            bottom body's upper face     c_l = LZ/2 - max(0, XI - x) tan(a_low)
//   Wu = T - max(a1, a_min)    wedge's upper face (x <= x_tip)
//   Wl = B + max(a2, a_min)    wedge's lower face (x <= x_tip)
// with (U, L) the main fracture's surfaces and a1, a2 the apertures (upper - lower) of the upper and
// lower branch fractures, all sampled at (origin + (x, y)). Where T - B < a_min (contact), T and B
// are moved apart symmetrically about (T + B)/2 to the gap a_min (the bodies never overlap). The wedge ends at
// the last grid column x_tip <= XI up to which its thickness Wu - Wl is >= the tip thickness
// everywhere; the void between x_tip and XI is the intersection zone. docs/geometry.md.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "rough/surface_io.hpp"
#include "solidgeo/body.hpp"
#include "solidgeo/gmsh_mesher.hpp"

namespace fracfsi::solid {

struct RoughSceneParams {
  double lx = 0.096, ly = 0.044, lz = 0.044;  // box, m
  double x_intersection = -1;                 // m; < 0: 0.4 lx
  double angle_upper = 15, angle_lower = 15;  // degrees between the main and the branch mid-planes
  double min_aperture = 1e-5;                 // m
  double tip_thickness = -1;                  // m; < 0: 2 h_fracture
  std::array<double, 2> origin{0, 0};         // surface coordinates of the box corner (0, 0)
  bool origin_given = false;                  // false: the lower-left corner of the main surfaces
  SizeSpec sizes;
};

struct RoughLayout {
  int nx = 0, ny = 0;                    // face grid cells
  std::vector<double> xs, ys;            // node coordinates
  std::vector<double> T, B, Wu, Wl;      // heights at node i + (nx+1) j (Wu, Wl for i <= itip)
  int itip = 0;
  double x_intersection = 0, x_tip = 0, tip_thickness = 0;
  std::array<long, 3> lifted{0, 0, 0};   // nodes raised to a_min: main, upper branch, lower branch
  double void_volume = 0;                // box minus bodies, integrated on the face grid
  std::array<double, 3> volumes{0, 0, 0};  // top_body, wedge, bottom_body, integrated likewise
  std::vector<std::string> notes;
  std::size_t node(int i, int j) const { return std::size_t(i) + std::size_t(nx + 1) * j; }
};

// fractures: main [, upper branch [, lower branch]]; missing branches reuse the main aperture.
// Throws UsageError / InputError naming the option or file when the scene does not fit.
RoughLayout rough_layout(const RoughSceneParams& p, const std::vector<rough::FracturePair>& fractures);

// The closed boundary triangulations of top_body, wedge and bottom_body: rough faces on the face
// grid, flat faces meshed by gmsh (built-in kernel) with the same size field.
std::vector<BodySurface> rough_body_surfaces(GmshSession& gmsh, const RoughLayout& lay, const RoughSceneParams& p);

// Tetrahedra of closed body surfaces (kept as they are), refined toward the faces flagged
// refine_toward (Distance + Threshold). Regions: body names; boundaries: the surface labels.
Mesh mesh_body_surfaces(GmshSession& gmsh, const std::vector<BodySurface>& bodies, const SizeSpec& sizes);

// The boundary triangulation of a region of a tetrahedral mesh (outward), labelled by the first
// boundary name of each facet ("" if unnamed).
BodySurface region_boundary(const Mesh& m, const std::string& region);

}  // namespace fracfsi::solid
