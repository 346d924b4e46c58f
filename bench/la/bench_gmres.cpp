// Benchmark of the fluid's iterative solver (issue 15: one GMRES in la/): on the Newton systems of
// stabilised Q1-Q1 Navier-Stokes (a 2D duct and a 3D box, built through the library and recorded
// by a solver kind registered here), the hand-written restarted GMRES that lib/fluid held until
// issue 15 against Eigen's GMRES, both with the node-block ILU(0) of la/block_ilu0.hpp:
//   loop   the old loop (modified Gram-Schmidt, Givens, right preconditioning), copied below
//   eigen  la's gmres-bilu0: Eigen::GMRES (Householder Arnoldi) on A M^-1, right preconditioning
//   left   Eigen::GMRES<SparseMatrix, BlockIlu0>: left preconditioning (stops on |M^-1 r|/|M^-1 b|)
// Restart 50, tolerance 1e-8 (the fluid's defaults). Median of 5 solves (thread CPU time and wall
// time); the ILU setup is common to all three.
//   build/bench/bench_gmres            # all systems, a Markdown table on stdout
//   build/bench/bench_gmres --small    # the small sizes only (a quick check)
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <unsupported/Eigen/IterativeSolvers>
#include <vector>

#include "base/error.hpp"
#include "base/resources.hpp"
#include "fluid/block_ilu_gmres.hpp"
#include "fluid/fluid_solver.hpp"
#include "la/block_ilu0.hpp"
#include "la/iterative_solvers.hpp"
#include "la/solver_checks.hpp"
#include "mesh/box.hpp"

using namespace fracfsi;

namespace {

struct System {
  SparseMatrix A;
  Vector b;
};

// A solver that records every system and solves it with gmres-bilu0 (the Newton iteration goes on).
class Recorder : public LinearSolver {
 public:
  Recorder(std::vector<System>* out, int bs, const SolverOptions& opt) : out_(out), inner_(make_block_ilu_gmres(opt, bs)) {}
  void factorize(const SparseMatrix& A) override {
    out_->push_back({A, Vector()});
    inner_->factorize(A);
  }
  Vector solve(const Vector& b) override {
    out_->back().b = b;
    return inner_->solve(b);
  }
  SolveInfo info() const override { return inner_->info(); }

 private:
  std::vector<System>* out_;
  std::unique_ptr<LinearSolver> inner_;
};

// Newton systems of a steady Navier-Stokes flow: parabolic inflow on the left, no-slip walls,
// do-nothing outflow on the right, Re = 50 on the channel width.
std::vector<System> fluid_systems(const BoxSpec& box) {
  static std::vector<System> rec;
  rec.clear();
  const int bs = box.dim + 1;
  register_solver_kind("bench-record", [bs](const SolverOptions& o) { return std::make_unique<Recorder>(&rec, bs, o); });
  const Mesh m = make_box(box);
  FluidParameters prm;
  prm.density = 1;
  prm.viscosity = 0.02;
  prm.linear_solver = "bench-record";
  prm.max_iterations = 3;
  FluidBoundaryConditions bc;
  bc.no_slip = box.dim == 2 ? std::vector<std::string>{"bottom", "top"}
                            : std::vector<std::string>{"bottom", "top", "front", "back"};
  bc.parabolic_inflow["left"] = 1.0;
  FluidSolver s(m, prm, bc);
  s.setup();
  try {
    s.solve_steady();
  } catch (const SolverError&) {  // not converged in 3 steps: the systems are what is wanted
  }
  return rec;
}

struct Run {
  int iterations = 0;
  double seconds = 0, cpu = 0, residual = 0;  // wall and thread CPU time of the solve
};

// Wall and CPU time of f (the CPU time is what counts on a shared machine).
template <class F>
Run timed(F f) {
  const double c0 = thread_cpu_seconds();
  la_detail::Stopwatch sw;
  Run run = f();
  run.seconds = sw.seconds();
  run.cpu = thread_cpu_seconds() - c0;
  return run;
}

// The hand-written loop of lib/fluid/block_ilu_gmres.cpp before issue 15 (restarted GMRES, Saad &
// Schultz 1986, right preconditioning), kept here as the reference it was measured against.
Run old_loop(const SparseMatrix& A, const BlockIlu0& ilu, const Vector& b, int m, int max_it, double tol) {
  const Index n = b.size();
  const double bnorm = b.norm();
  Vector x = Vector::Zero(n);
  Run run;
  std::vector<Vector> V(size_t(m) + 1);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m + 1, m);
  Eigen::VectorXd cs(m), sn(m), g(m + 1);
  Vector z, w;
  double rel = 1;
  while (run.iterations < max_it) {
    Vector r = b - A * x;
    double beta = r.norm();
    rel = beta / bnorm;
    if (rel <= tol) break;
    V[0] = r / beta;
    g.setZero();
    g[0] = beta;
    int j = 0;
    for (; j < m && run.iterations < max_it; ++j) {
      ++run.iterations;
      ilu.apply(V[size_t(j)], z);
      w = A * z;
      for (int i = 0; i <= j; ++i) {
        H(i, j) = w.dot(V[size_t(i)]);
        w -= H(i, j) * V[size_t(i)];
      }
      H(j + 1, j) = w.norm();
      const bool happy = !(H(j + 1, j) > 0);
      if (!happy) V[size_t(j) + 1] = w / H(j + 1, j);
      for (int i = 0; i < j; ++i) {
        const double t = cs[i] * H(i, j) + sn[i] * H(i + 1, j);
        H(i + 1, j) = -sn[i] * H(i, j) + cs[i] * H(i + 1, j);
        H(i, j) = t;
      }
      const double den = std::hypot(H(j, j), H(j + 1, j));
      cs[j] = den > 0 ? H(j, j) / den : 1.0;
      sn[j] = den > 0 ? H(j + 1, j) / den : 0.0;
      H(j, j) = den;
      H(j + 1, j) = 0;
      g[j + 1] = -sn[j] * g[j];
      g[j] = cs[j] * g[j];
      rel = std::abs(g[j + 1]) / bnorm;
      if (rel <= tol || happy) {
        ++j;
        break;
      }
    }
    Eigen::VectorXd y = H.topLeftCorner(j, j).triangularView<Eigen::Upper>().solve(g.head(j));
    Vector s = Vector::Zero(n);
    for (int i = 0; i < j; ++i) s += y[i] * V[size_t(i)];
    ilu.apply(s, z);
    x += z;
    if (rel <= tol) break;
  }
  run.residual = la_detail::relative_residual(A, x, b);
  return run;
}

Run eigen_right(LinearSolver& s, const Vector& b) {
  Run run;
  s.solve(b);
  run.iterations = s.info().iterations;
  run.residual = s.info().residual;
  return run;
}

Run eigen_left(Eigen::GMRES<SparseMatrix, BlockIlu0>& g, const SparseMatrix& A, const Vector& b) {
  Run run;
  const Vector x = g.solve(b);
  run.iterations = int(g.iterations());
  run.residual = la_detail::relative_residual(A, x, b);
  return run;
}

template <class F>
Run median_of_5(F f) {
  std::vector<Run> r;
  for (int k = 0; k < 5; ++k) r.push_back(timed(f));
  Run m = r[0];
  std::vector<double> w, c;
  for (const Run& x : r) w.push_back(x.seconds), c.push_back(x.cpu);
  std::nth_element(w.begin(), w.begin() + 2, w.end());
  std::nth_element(c.begin(), c.begin() + 2, c.end());
  m.seconds = w[2], m.cpu = c[2];
  return m;
}

void bench(const std::string& name, const BoxSpec& box) {
  const std::vector<System> sys = fluid_systems(box);
  const int bs = box.dim + 1, restart = 50, max_it = 3000;
  const double tol = 1e-8;
  for (size_t k = 0; k < sys.size(); ++k) {
    const SparseMatrix& A = sys[k].A;
    const Vector& b = sys[k].b;
    la_detail::Stopwatch sw;
    BlockIlu0 ilu(bs);
    ilu.compute(A);
    const double setup = sw.seconds();
    SolverOptions opt;
    opt.tolerance = tol;
    opt.gmres_restart = restart;
    opt.block_size = bs;
    auto right = make_block_ilu_gmres_solver(opt);
    right->factorize(A);
    Eigen::GMRES<SparseMatrix, BlockIlu0> left;
    left.preconditioner().set_block_size(bs);
    left.set_restart(restart);
    left.setMaxIterations(max_it);
    left.setTolerance(tol);
    left.compute(A);
    const Run a = median_of_5([&] { return old_loop(A, ilu, b, restart, max_it, tol); });
    const Run e = median_of_5([&] { return eigen_right(*right, b); });
    const Run l = median_of_5([&] { return eigen_left(left, A, b); });
    auto cell = [](const Run& r) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "%d / %.3f / %.3f / %.1e", r.iterations, r.cpu, r.seconds, r.residual);
      return std::string(buf);
    };
    std::printf("| %s, Newton step %zu | %ld | %.3f | %s | %s | %s |\n", name.c_str(), k + 1, long(A.rows()), setup,
                cell(a).c_str(), cell(e).c_str(), cell(l).c_str());
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const bool small = argc > 1 && std::strcmp(argv[1], "--small") == 0;
  std::printf("| system | dofs | ILU setup (s) | loop: it / CPU s / wall s / residual | eigen (right): it / CPU s / wall "
              "s / residual | eigen left: it / CPU s / wall s / residual |\n|---|---|---|---|---|---|\n");
  BoxSpec d2;
  d2.dim = 2;
  d2.hi = {8, 1, 1};
  d2.n = small ? std::array<int, 3>{64, 8, 1} : std::array<int, 3>{320, 40, 1};
  bench(small ? "2D duct 64x8" : "2D duct 320x40", d2);
  BoxSpec d3;
  d3.dim = 3;
  d3.hi = {4, 1, 1};
  d3.n = small ? std::array<int, 3>{16, 4, 4} : std::array<int, 3>{48, 12, 12};
  bench(small ? "3D box 16x4x4" : "3D box 48x12x12", d3);
  return 0;
}
