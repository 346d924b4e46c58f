"""Peer of bench/fluid/boxes.py: FEniCSx 0.5 (Debian python3-dolfinx) on the same hex box as
solve-fluid (create_box, n^3 hexahedra of the cube [0, L]^3), Q1-Q1 with pressure stabilisation
(Brezzi-Pitkaranta / PSPG: -tau (grad p, grad q), tau = h^2 / (40 mu), h the edge length; close to
fracfsi's Stokes-limit tau_M / rho = h^2 / (24 sqrt 3 mu)), traction -p n with p = P_IN on x = 0 and
0 on x = L, no-slip on the y and z sides. Navier-Stokes adds rho (grad u) u (Galerkin, Newton).

usage: fenicsx_box.py N L RHO MU P_IN stokes|ns mumps|iterative
  mumps      LU by MUMPS (-ksp_type preonly -pc_type lu -pc_factor_mat_solver_type mumps)
  iterative  Stokes only, the best setting we found: MINRES with the block-diagonal
             preconditioner diag(A_u, M_p / mu + tau L_p) (Elman, Silvester & Wathen, ch. 4), each
             block by one BoomerAMG V-cycle (PCFIELDSPLIT additive on the two index sets)
Prints one JSON line: nodes, dofs, flow_rate (through x = L), newton, linear_iterations (sum),
assemble_s and solve_s (process CPU), the setup (mesh, forms) outside them.
"""
import json
import sys
import time

import numpy as np
import ufl
from dolfinx import fem, mesh
from dolfinx.fem import petsc as fpetsc
from mpi4py import MPI
from petsc4py import PETSc

N, L, RHO, MU, P_IN = int(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5])
FLOW, SOLVER = sys.argv[6], sys.argv[7]
cpu = time.process_time

msh = mesh.create_box(MPI.COMM_WORLD, [np.zeros(3), np.full(3, L)], [N, N, N], mesh.CellType.hexahedron)
cell = msh.ufl_cell()
W = fem.FunctionSpace(msh, ufl.MixedElement([ufl.VectorElement("Lagrange", cell, 1), ufl.FiniteElement("Lagrange", cell, 1)]))
V, v_dofs = W.sub(0).collapse()
_, p_dofs = W.sub(1).collapse()

walls = mesh.locate_entities_boundary(msh, 2, lambda x: np.isclose(x[1], 0) | np.isclose(x[1], L) |
                                      np.isclose(x[2], 0) | np.isclose(x[2], L))
zero = fem.Function(V)
bc = fem.dirichletbc(zero, fem.locate_dofs_topological((W.sub(0), V), 2, walls), W.sub(0))
left = mesh.locate_entities_boundary(msh, 2, lambda x: np.isclose(x[0], 0))
right = mesh.locate_entities_boundary(msh, 2, lambda x: np.isclose(x[0], L))
facets = np.concatenate([left, right])
order = np.argsort(facets)
tags = mesh.meshtags(msh, 2, facets[order], np.concatenate([np.full(len(left), 1), np.full(len(right), 2)]).astype(np.int32)[order])
ds = ufl.Measure("ds", domain=msh, subdomain_data=tags)
nrm = ufl.FacetNormal(msh)

w = fem.Function(W)
u, p = ufl.split(w)
v, q = ufl.TestFunctions(W)
du, dp = ufl.TrialFunctions(W)
h = L / N
tau = h * h / (40 * MU)
F = (MU * ufl.inner(ufl.grad(u), ufl.grad(v)) - p * ufl.div(v) - q * ufl.div(u)
     - tau * ufl.inner(ufl.grad(p), ufl.grad(q))) * ufl.dx + P_IN * ufl.inner(nrm, v) * ds(1)
if FLOW == "ns":
    F += RHO * ufl.inner(ufl.grad(u) * u, v) * ufl.dx
J = ufl.derivative(F, w, ufl.TrialFunction(W))
Fc, Jc = fem.form(F), fem.form(J)
A = fpetsc.create_matrix(Jc)
b = fpetsc.create_vector(Fc)
dx = A.createVecRight()

ksp = PETSc.KSP().create(msh.comm)
opts = PETSc.Options()
P = None
if SOLVER == "mumps":
    opts["ksp_type"] = "preonly"
    opts["pc_type"] = "lu"
    opts["pc_factor_mat_solver_type"] = "mumps"
else:
    Pform = (MU * ufl.inner(ufl.grad(du), ufl.grad(v)) + (1 / MU) * dp * q
             + tau * ufl.inner(ufl.grad(dp), ufl.grad(q))) * ufl.dx
    Pc = fem.form(Pform)
    P = fpetsc.create_matrix(Pc)
    if FLOW == "ns":  # GMRES with this preconditioner stagnates (left) or breaks down (right) at Re 100
        raise SystemExit("fenicsx_box: no iterative setting for Navier-Stokes (see bench/fluid/boxes.py)")
    opts["ksp_type"] = "minres"
    opts["ksp_rtol"] = 1e-8
    opts["ksp_max_it"] = 5000
    opts["pc_type"] = "fieldsplit"
    opts["pc_fieldsplit_type"] = "additive"
    for f in ("u", "p"):
        opts[f"fieldsplit_{f}_ksp_type"] = "preonly"
        opts[f"fieldsplit_{f}_pc_type"] = "hypre"
        opts[f"fieldsplit_{f}_pc_hypre_type"] = "boomeramg"
    ksp.getPC().setType("fieldsplit")
    ksp.getPC().setFieldSplitIS(("u", PETSc.IS().createGeneral(np.sort(np.asarray(v_dofs, dtype=np.int32)))),
                                ("p", PETSc.IS().createGeneral(np.sort(np.asarray(p_dofs, dtype=np.int32)))))
ksp.setFromOptions()

t_asm = t_solve = 0.0
its = 0
newton = 0
r0 = None
for k in range(20):
    t0 = cpu()
    with b.localForm() as bl:
        bl.set(0)
    fpetsc.assemble_vector(b, Fc)
    fpetsc.apply_lifting(b, [Jc], [[bc]], x0=[w.vector], scale=-1.0)
    b.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
    fpetsc.set_bc(b, [bc], w.vector, -1.0)
    r = b.norm()
    r0 = r if r0 is None else r0
    if k > 0 and (r <= 1e-8 * r0 or FLOW == "stokes"):
        t_asm += cpu() - t0
        break
    A.zeroEntries()
    fpetsc.assemble_matrix(A, Jc, bcs=[bc])
    A.assemble()
    if P is not None:
        P.zeroEntries()
        fpetsc.assemble_matrix(P, Pc, bcs=[bc])
        P.assemble()
    t_asm += cpu() - t0
    t0 = cpu()
    ksp.setOperators(A, P if P is not None else A)
    ksp.solve(b, dx)
    t_solve += cpu() - t0
    if ksp.getConvergedReason() < 0:
        raise SystemExit(f"fenicsx_box: KSP diverged ({ksp.getConvergedReason()})")
    its += ksp.getIterationNumber()
    newton += 1
    w.vector.axpy(-1.0, dx)
    w.x.scatter_forward()

uh = w.sub(0).collapse()
Q = msh.comm.allreduce(fem.assemble_scalar(fem.form(ufl.inner(uh, nrm) * ds(2))), op=MPI.SUM)
print(json.dumps(dict(nodes=msh.geometry.x.shape[0], dofs=W.dofmap.index_map.size_global * W.dofmap.index_map_bs, flow_rate=Q,
                      newton=newton, linear_iterations=its, assemble_s=t_asm, solve_s=t_solve)))
