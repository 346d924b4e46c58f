// The pressure mass part of the Schur-complement approximation for the fieldsplit solver (la kind
// "fieldsplit", la/petsc_fieldsplit.hpp): for the stabilised Stokes/Oseen saddle point system
// [A B^T; B -C] (C the PSPG block) the Schur complement C + B A^-1 B^T is spectrally equivalent,
// uniformly in h, to C + (1/nu_eff) M_p (Silvester & Wathen 1994, SINUM 31:1352; Elman, Silvester &
// Wathen 2014, ch. 4 and 9.2), where the grad-div term rho tau_C div div (eq. of tau_C in
// fluid/stabilization.hpp) adds to the viscosity: nu_eff = mu + rho tau_C, cell by cell
// (Olshanskii & Reusken 2002 for the augmented Lagrangian effect of grad-div).
#pragma once

#include "la/types.hpp"
#include "mesh/mesh.hpp"
#include "transfer/cut_cells.hpp"

namespace fracfsi {

// Scalar nodal matrix (one row per mesh point): int N_i N_j / (mu + rho tau_C) over the volume
// cells, tau_C of the Stokes limit (u = 0) and of the time step dt (<= 0: steady). With `cut`: over
// the fluid domain only (Cut cells by their fluid-part points, Solid cells not at all).
SparseMatrix schur_pressure_mass(const Mesh& mesh, double density, double viscosity, double dt = 0,
                                 const CutCells* cut = nullptr);

}  // namespace fracfsi
