#include "fluid/block_ilu_gmres.hpp"

#include <stdexcept>

#include "base/error.hpp"
#include "la/iterative_solvers.hpp"

namespace fracfsi {

std::unique_ptr<LinearSolver> make_block_ilu_gmres(const SolverOptions& opt, int block_size) {
  SolverOptions o = opt;
  o.block_size = block_size;
  return make_block_ilu_gmres_solver(o);
}

std::unique_ptr<LinearSolver> make_fluid_linear_solver(const std::string& kind, int dim, long num_nodes,
                                                      const SolverOptions& opt, std::string* chosen) {
  std::string k = kind;
  if (k == "auto") k = (dim == 2 || num_nodes <= kAutoIterativeNodeLimit) ? "umfpack" : "gmres-bilu0";
  if (chosen) *chosen = k;
  if (k == "gmres-bilu0") return make_block_ilu_gmres(opt, dim + 1);
  if (k == "petsc") {  // rows split by whole nodes, the (d+1) x (d+1) node blocks known to PETSc
    SolverOptions o = opt;
    o.block_size = dim + 1;
    return make_solver(k, o);
  }
  try {
    return make_solver(k, opt);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("option '--linear-solver': ") + e.what() + " or gmres-bilu0");
  }
}

}  // namespace fracfsi
