// The benchmark scenes of von Planta et al. (Sec. "Benchmark problems"): a rigid solid of three
// bodies (upper plate, wedge, lower plate) filling the fluid box except for two short branch
// channels on the left that merge into one long main channel on the right, in 2D (x, y) and in 3D
// (the x-z section extruded along y). Layout, dimensions and names: docs/geometry.md.
#pragma once

#include <vector>

#include "solidgeo/body.hpp"

namespace fracfsi::solid {

struct BenchmarkParams {
  int dim = 2;
  double length = 0.01;          // box along x (flow direction), m
  double height = 0.005;         // box across the channels: y in 2D, z in 3D, m
  double width = 0.005;          // 3D only: extrusion along y, m
  double aperture = 3e-4;        // channel width perpendicular to its walls, m (all three channels)
  double x_intersection = 2e-3;  // where the branch centre lines meet the main one, m
  double angle_upper = 30;       // degrees between main channel and upper branch
  double angle_lower = 40;       // degrees between main channel and lower branch
};

struct BenchmarkLayout {
  std::vector<LabeledPolygon> bodies;  // upper_plate, wedge, lower_plate (counter-clockwise)
  LabeledPolygon fluid;                // the channels, with inlet / outlet / walls
  double box_area() const;             // length x height
};

// Throws UsageError (naming the option) if the channels do not fit in the box.
BenchmarkLayout benchmark_layout(const BenchmarkParams& p);

}  // namespace fracfsi::solid
