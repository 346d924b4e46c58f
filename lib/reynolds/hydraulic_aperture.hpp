// The hydraulic aperture of a Reynolds solution between two pressure boundaries (docs/reynolds.md):
//   a_h^3 = 12 mu Q L / (dp W),
// Q the flow into the high-pressure boundary, dp the pressure difference, L the distance between the
// two boundaries' node centroids, W the length of the inlet boundary.
#pragma once

#include <string>

#include "reynolds/fracture_surface.hpp"
#include "reynolds/reynolds_problem.hpp"

namespace fracfsi {

struct HydraulicAperture {
  bool defined = false;  // exactly two pressure boundaries with different pressures
  std::string inlet, outlet;
  double pressure_drop = 0, flow = 0, length = 0, width = 0;
  double transmissivity = 0;  // Q L / (dp W) = a_h^3 / (12 mu), m^3/(Pa s)
  double aperture = 0;        // a_h, m
};

HydraulicAperture hydraulic_aperture(const FractureSurface& s, const ReynoldsParameters& prm,
                                     const ReynoldsBoundaryConditions& bc, const ReynoldsSolution& sol);

}  // namespace fracfsi
