// The block preconditioner of kind "fieldsplit" (la/petsc_solver.hpp) for the stabilised
// equal-order saddle-point system, unknowns interleaved per node (velocity 0..bs-2, pressure bs-1):
// PETSc PCFIELDSPLIT of type Schur with the upper block-triangular factorisation (Elman, Silvester
// & Wathen 2014, sec. 9.1; PETSc 3.18 manual, "Solving Block Matrices"), the velocity block A_00 by
// one BoomerAMG V-cycle (hypre, unknown-based coarsening of the d components, PETSc passes the
// block size; strong threshold 0.5 for 3D): 17 iterations at 1.2e4 and at 1e5 nodes. GAMG
// (-fieldsplit_u_pc_type gamg, with -fieldsplit_u_mg_levels_pc_type sor) takes 0.75x the memory but
// its count grows 1.37x per 8.5x the nodes (docs/fluid.md). The Schur complement gets one
// BoomerAMG V-cycle too (GAMG there needs 10x the iterations), on the user matrix
// S_p = C + M_p / (mu + rho tau_C) (fluid/schur_preconditioner.hpp), supplied with
// PC_FIELDSPLIT_SCHUR_PRE_USER. Run with OMP_NUM_THREADS=1 (Debian's hypre uses OpenMP).
// Not PCLSC (it ignores the A_11 = C block of PSPG) and not selfp (diag(A_00)^-1 scaling: h-dependent).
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
