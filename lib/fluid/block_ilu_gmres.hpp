// Iterative solver for the stabilised equal-order Navier-Stokes Jacobian: restarted GMRES (Saad &
// Schultz 1986; Eigen's, la/iterative_solvers.hpp) with right preconditioning by a node-block
// ILU(0) (la/block_ilu0.hpp): the (d+1) x (d+1) blocks of velocity and pressure at a node are
// factorised together, which is what makes ILU work on the coupled system (PSPG gives the
// pressure block its diagonal; a scalar ILU(0) would pivot on the small pressure entries alone).
// Kind "gmres-bilu0" in make_fluid_linear_solver.
#pragma once

#include <memory>
#include <string>

#include "la/linear_solver.hpp"

namespace fracfsi {

// block_size: dofs per node (interleaved, dof = node * block_size + comp).
std::unique_ptr<LinearSolver> make_block_ilu_gmres(const SolverOptions& opt, int block_size);

// The fluid solver's linear-solver choice: "auto" = umfpack for 2D and for 3D up to
// kAutoIterativeNodeLimit nodes, auto_iterative_kind() above and also where the LU's predicted
// memory exceeds the limit (base/memory_limit; the method then says why): the measured table of
// docs/fluid.md, "Linear solvers" (3D Stokes boxes: UMFPACK 3.4 s at 6 859 nodes, 28 s at 12 167;
// fieldsplit 4.1 s and 5-10 s). With `coupled` — a volume coupling (fsi rows whose pressure
// holds only PSPG terms: the multiplier-coupled 35 502-node benchmark3d CI case did not finish in
// 11 min with fieldsplit) or simplex cells (fewer couplings per row, so the LU is cheap and the
// AMG V-cycle is not: 96 iterations on the 28 653-node body-fitted benchmark3d channels) — the
// previous table: umfpack up to kAutoCoupledIterativeNodeLimit nodes,
// gmres-bilu0 above. With `cut` (the cut-cell coupling: active unknowns only, Nitsche walls, ghost
// penalty) the same: on the 17 830-node benchmark3d CI cut system UMFPACK takes 72 s, gmres-bilu0 62 s
// (92 iterations) and fieldsplit 197 s (156-158 iterations: the thin channels' Schur complement is
// far from M_p, and one BoomerAMG V-cycle on the cut velocity block degrades with h). Otherwise
// "gmres-bilu0", "fieldsplit" (velocity-pressure blocks of d + 1 interleaved unknowns; opt.schur_mass) or any la/ kind (an explicit "umfpack" that does not fit
// throws FactorMemoryError: exit 1).
std::unique_ptr<LinearSolver> make_fluid_linear_solver(const std::string& kind, int dim, long num_nodes,
                                                      const SolverOptions& opt, std::string* chosen = nullptr,
                                                      bool coupled = false, bool cut = false);
constexpr long kAutoIterativeNodeLimit = 8000;
constexpr long kAutoCoupledIterativeNodeLimit = 100000;
// "fieldsplit" in a PETSc build, else "gmres-bilu0".
std::string auto_iterative_kind();

}  // namespace fracfsi
