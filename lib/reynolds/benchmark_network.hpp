// The benchmark scenes' channel networks for the Reynolds model (docs/reynolds.md, "benchmark2d",
// "benchmark3d"): the layout of surf2solid --scene benchmark2d|benchmark3d (docs/geometry.md) with
// each channel of constant normal aperture a as a plane of the network: the main channel's
// mid-plane z = H/2 for XI <= x <= L, the branches' from the junction line (XI, H/2) to x = 0 at
// their angles. benchmark3d: the planes span the box width W along y (front y = 0, back y = W).
// benchmark2d: the 1D network of the channels' centre lines, as its extrusion one element wide over
// the unit depth 1 m along y (the pressure does not depend on y, so P1 on the strip is the 1D P1
// solution, exactly linear along each channel); its x-z plane is the scene's x-y plane.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "reynolds/fracture_surface.hpp"
#include "reynolds/reynolds_problem.hpp"

namespace fracfsi {

struct BenchmarkNetworkParams {
  int dim = 2;                         // 2: benchmark2d, 3: benchmark3d
  double length = 0.01;                // L, m
  double width = 0.005;                // benchmark3d: the box width W (y), m
  double height = 0.005;               // H (across the channels: the scene's y in 2D, z in 3D), m
  double aperture = 3e-4;              // a, normal to every channel, m
  double x_intersection = 0.002;       // XI, m
  double angle_upper = 30, angle_lower = 40;  // degrees
};

// A channel of the network: the triangles of plane `plane`, its unit direction along the flow
// (+x), its length along that direction, and the depth the flow is given per (1 m in 2D, else 0).
struct NetworkChannel {
  std::string name;
  int plane = 0;
  Eigen::Vector3d tangent{1, 0, 0};
  double length = 0;
  double unit_depth = 0;
};

struct BenchmarkNetwork {
  FractureSurface surface;
  std::vector<NetworkChannel> channels;  // main, upper, lower
};

// Boundaries: inlet (x = 0, both branch mouths), outlet (x = L), front (y = 0), back (y = W or the
// unit depth), and the planes' own main_right, upper_left, lower_left, ...; node spacing about a
// along the channels (any spacing is exact), one element across in 2D. InputError for a layout
// outside the box.
BenchmarkNetwork benchmark_network(const BenchmarkNetworkParams& p);

// The flow rate along a channel: (1/length) Σ_e |e| q_e · tangent over its open triangles, the mean
// over the channel of the flow through its cross-sections (each the same where the channel has no
// other inflow), m^3/s; per unit depth (m^2/s) when unit_depth > 0.
double channel_flow_rate(const FractureSurface& s, const ReynoldsSolution& sol, const NetworkChannel& c);

}  // namespace fracfsi
