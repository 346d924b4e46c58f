// The block preconditioner of kind "fieldsplit" (la/petsc_solver.hpp) for the stabilised
// equal-order saddle-point system, unknowns interleaved per node (velocity 0..bs-2, pressure bs-1):
// PETSc PCFIELDSPLIT of type Schur with the upper block-triangular factorisation (Elman, Silvester
// & Wathen 2014, sec. 9.1; PETSc 3.18 manual, "Solving Block Matrices"), the velocity block A_00 by
// one GAMG V-cycle (smoothed aggregation of whole nodes, block size d: the d translations as near
// null space; SOR smoothing, which is robust for the convective block where PETSc's default Chebyshev/Jacobi
// is not (12 167-node box at Re 83: 32 against 57 iterations, Stokes 19 against 30); BoomerAMG, -fieldsplit_u_pc_type hypre, keeps the count flat but costs 1.4x the memory
// and more time: docs/fluid.md), the Schur complement by one BoomerAMG V-cycle (hypre; GAMG there
// needs 10x the iterations) on the user matrix S_p = C + M_p / (mu + rho tau_C)
// (fluid/schur_preconditioner.hpp) supplied with PC_FIELDSPLIT_SCHUR_PRE_USER. Not PCLSC (it
// ignores the A_11 = -C block of PSPG) and not selfp (diag(A_00)^-1 scaling: h-dependent).
// The system must read [A -B^T; B C] with C >= 0 (fluid/ns_element's signs), whose Schur
// complement C + B A^-1 B^T is SPD; pressure rows with a negative diagonal are negated first.
#pragma once

#include <string>
#include <utility>
#include <vector>

#ifdef FRACFSI_HAVE_PETSC
#include <petscksp.h>
#endif

namespace fracfsi::la_detail {

// The PETSc options the fieldsplit kind uses, unless given on the command line (name, value).
std::vector<std::pair<std::string, std::string>> fieldsplit_default_options();
// The same as one line of "-name value" words, with those the options database overrides.
std::string fieldsplit_options_text();

#ifdef FRACFSI_HAVE_PETSC
// ksp: GMRES(restart), right-preconditioned, by the fieldsplit above on bs interleaved fields;
// Sp: the Schur complement's preconditioning matrix (the pressure rows' layout); the fields are the
// index sets isu, isp (a MATNEST's) or, when null, the interleaved components. Then KSPSetFromOptions.
PetscErrorCode configure_fieldsplit(KSP ksp, PetscInt bs, Mat Sp, PetscInt restart, IS isu = nullptr, IS isp = nullptr);
#endif

}  // namespace fracfsi::la_detail
