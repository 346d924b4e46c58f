// P1 finite elements for the Reynolds equation on surface triangles (docs/reynolds.md): the element
// transmissivity is the exact mean of a_h^3 / (12 mu) over the triangle (a_h the P1 interpolant of
// the nodal apertures), contact triangles leave the system, open islands without a pressure
// boundary are dropped (mesh/components.hpp), the SPD system is solved directly (la/linear_solver).
#pragma once

#include "reynolds/fracture_surface.hpp"
#include "reynolds/reynolds_problem.hpp"

namespace fracfsi {

// InputError for an unknown boundary name or no pressure boundary; SolverError when no open node
// reaches a pressure boundary or the linear solve fails.
ReynoldsSolution solve_reynolds(const FractureSurface& s, const ReynoldsParameters& prm,
                                const ReynoldsBoundaryConditions& bc, const std::string& source = "");

// Mean of (linear a)^3 over a triangle with nodal values a0, a1, a2 (exact: degree-3 monomials / 10).
double mean_cubed_aperture(double a0, double a1, double a2);

}  // namespace fracfsi
