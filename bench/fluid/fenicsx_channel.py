"""Peer for bench/fluid: steady Navier-Stokes in the 2D channel with FEniCSx (Debian python3-dolfinx
0.5), Taylor-Hood Q2-Q1 on the same quadrilateral grid as fracfsi, Newton, pressure traction
-p n left/right (Laplacian viscous form, as fracfsi). Prints one JSON line: time, dofs, flow rate,
nodal velocity at the grid vertices (for the L2 comparison)."""
import json
import logging
logging.disable(logging.INFO)
import sys
import time

import numpy as np
import ufl
from dolfinx import fem, mesh
from dolfinx.fem.petsc import NonlinearProblem
from dolfinx.nls.petsc import NewtonSolver
from mpi4py import MPI
from petsc4py import PETSc

L, W, NX, NY, RHO, MU, DP = (float(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]),
                             float(sys.argv[5]), float(sys.argv[6]), float(sys.argv[7]))
t0 = time.perf_counter()
msh = mesh.create_rectangle(MPI.COMM_WORLD, [np.array([0, 0]), np.array([L, W])], [NX, NY],
                            mesh.CellType.quadrilateral)
P2 = ufl.VectorElement("Lagrange", msh.ufl_cell(), 2)
P1 = ufl.FiniteElement("Lagrange", msh.ufl_cell(), 1)
V = fem.FunctionSpace(msh, ufl.MixedElement([P2, P1]))
w = fem.Function(V)
u, p = ufl.split(w)
v, q = ufl.TestFunctions(V)
fdim = msh.topology.dim - 1
walls = mesh.locate_entities_boundary(msh, fdim, lambda x: np.isclose(x[1], 0) | np.isclose(x[1], W))
V0, _ = V.sub(0).collapse()
zero = fem.Function(V0)
bc = fem.dirichletbc(zero, fem.locate_dofs_topological((V.sub(0), V0), fdim, walls), V.sub(0))
left = mesh.locate_entities_boundary(msh, fdim, lambda x: np.isclose(x[0], 0))
tags = mesh.meshtags(msh, fdim, left, np.full(len(left), 1, dtype=np.int32))
ds = ufl.Measure("ds", domain=msh, subdomain_data=tags)
n = ufl.FacetNormal(msh)
F = (RHO * ufl.inner(ufl.grad(u) * u, v) + MU * ufl.inner(ufl.grad(u), ufl.grad(v)) - p * ufl.div(v)
     + q * ufl.div(u)) * ufl.dx + DP * ufl.inner(n, v) * ds(1)
problem = NonlinearProblem(F, w, bcs=[bc])
solver = NewtonSolver(MPI.COMM_WORLD, problem)
solver.rtol, solver.atol = 1e-10, 1e-14
ksp = solver.krylov_solver
ksp.setType("preonly")
ksp.getPC().setType("lu")
ksp.getPC().setFactorSolverType("mumps")
its, ok = solver.solve(w)
t_solve = time.perf_counter() - t0
uh = w.sub(0).collapse()
right = mesh.locate_entities_boundary(msh, fdim, lambda x: np.isclose(x[0], L))
rtags = mesh.meshtags(msh, fdim, right, np.full(len(right), 2, dtype=np.int32))
dsr = ufl.Measure("ds", domain=msh, subdomain_data=rtags)
Q = fem.assemble_scalar(fem.form(ufl.inner(uh, n) * dsr(2)))
# vertex values: interpolate into Q1 and read by coordinates
Q1 = fem.VectorFunctionSpace(msh, ("Lagrange", 1))
u1 = fem.Function(Q1)
u1.interpolate(uh)
xy = Q1.tabulate_dof_coordinates()[:, :2]
vals = u1.x.array.reshape(-1, 2)
print(json.dumps({"seconds": t_solve, "dofs": V.dofmap.index_map.size_global * V.dofmap.index_map_bs,
                  "newton": int(its), "flow_rate": float(Q), "xy": xy.tolist(), "u": vals.tolist()}))
