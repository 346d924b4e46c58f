"""Peer for bench/fluid: steady Navier-Stokes in the body-fitted channels of the 2D benchmark with
FEniCSx (Debian python3-dolfinx 0.5), Taylor-Hood P2-P1 on the very triangle mesh that fracfsi
solves on (read from the fracfsi .h5: /mesh/points, /mesh/cells/triangle, boundary facets from
/mesh/boundaries/{inlet,outlet,walls}).

  /usr/bin/python3 fenicsx_channels.py MESH.h5 FRACFSI_OUT.h5 RHO MU P_IN P_OUT

Weak form as fracfsi's (docs/fluid.md): rho (grad u) u . v + mu grad u : grad v - p div v + q div u,
pressure as the Neumann traction -p n on inlet/outlet (do-nothing form), no-slip on walls;
Newton (NonlinearProblem/NewtonSolver) to |F| <= 1e-9 |F(0)|, LU (MUMPS). Then the relative L2 difference
||u_fenicsx - u_fracfsi||_L2 / ||u_fenicsx||_L2 with u_fracfsi the P1 field of FRACFSI_OUT on the
same vertices (exact quadrature of degree 6), the flow rates through inlet and outlet, DOFs.
Prints one JSON line. Times: process CPU seconds (time.process_time) and wall seconds of
mesh + spaces + forms (setup, includes the JIT cache lookup) and of the Newton solve; imports excluded.
"""
import json
import logging
import sys
import time

logging.disable(logging.INFO)

import h5py
import numpy as np
import ufl
from dolfinx import cpp as _cpp
from dolfinx import fem, mesh
from dolfinx.fem.petsc import NonlinearProblem, assemble_vector, set_bc
from dolfinx.nls.petsc import NewtonSolver
from mpi4py import MPI
from petsc4py import PETSc
from scipy.spatial import cKDTree

MESH, FROUT = sys.argv[1], sys.argv[2]
RHO, MU, P_IN, P_OUT = (float(a) for a in sys.argv[3:7])
TAGS = {"inlet": 1, "outlet": 2, "walls": 3}

c0, w0 = time.process_time(), time.perf_counter()
with h5py.File(MESH, "r") as f:
    pts = f["mesh/points"][:, :2].copy()
    tri = f["mesh/cells/triangle/connectivity"][:].astype(np.int64)
    fgrp = f["mesh/facets/line"]
    fconn = fgrp["connectivity"][:].astype(np.int64)
    foff = int(fgrp.attrs.get("offset", 0))
    marked, values = [], []
    for name, tag in TAGS.items():
        ids = f["mesh/boundaries/" + name][:] - foff
        marked.append(fconn[ids])
        values.append(np.full(len(ids), tag, dtype=np.int32))
marked, values = np.vstack(marked), np.concatenate(values)

domain = ufl.Mesh(ufl.VectorElement("Lagrange", ufl.triangle, 1))
msh = mesh.create_mesh(MPI.COMM_WORLD, tri, pts, domain)
fdim = msh.topology.dim - 1
ent, val = _cpp.io.distribute_entity_data(msh._mesh, fdim, marked, values)
msh.topology.create_connectivity(fdim, msh.topology.dim)
ft = mesh.meshtags_from_entities(msh, fdim, _cpp.graph.AdjacencyList_int32(ent), val.astype(np.int32))

P2 = ufl.VectorElement("Lagrange", msh.ufl_cell(), 2)
P1 = ufl.FiniteElement("Lagrange", msh.ufl_cell(), 1)
W = fem.FunctionSpace(msh, ufl.MixedElement([P2, P1]))
w = fem.Function(W)
u, p = ufl.split(w)
v, q = ufl.TestFunctions(W)
V0, _ = W.sub(0).collapse()
zero = fem.Function(V0)
wall_facets = ft.indices[ft.values == TAGS["walls"]]
bc = fem.dirichletbc(zero, fem.locate_dofs_topological((W.sub(0), V0), fdim, wall_facets), W.sub(0))
ds = ufl.Measure("ds", domain=msh, subdomain_data=ft)
n = ufl.FacetNormal(msh)
F = ((RHO * ufl.inner(ufl.grad(u) * u, v) + MU * ufl.inner(ufl.grad(u), ufl.grad(v)) - p * ufl.div(v)
      + q * ufl.div(u)) * ufl.dx
     + P_IN * ufl.inner(n, v) * ds(TAGS["inlet"]) + P_OUT * ufl.inner(n, v) * ds(TAGS["outlet"]))
problem = NonlinearProblem(F, w, bcs=[bc])
# Stopping: |F(w)| <= 1e-9 |F(0)| (fracfsi's --tolerance default). dolfinx 0.5's own relative test
# divides by a reference set after the first update (seen: |F| 8.7e-5 -> 5.5e-9 reported as
# 6.8e-11 relative, i.e. one Newton step on the a/16 mesh), so it is switched off and the
# absolute tolerance is set from the residual of the initial state w = 0 here.
r0 = assemble_vector(problem.L)
r0.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
set_bc(r0, [bc], w.vector, -1.0)
r0 = r0.norm()
solver = NewtonSolver(MPI.COMM_WORLD, problem)
solver.convergence_criterion = "residual"
solver.rtol, solver.atol, solver.max_it = 1e-300, 1e-9 * r0, 30
ksp = solver.krylov_solver
ksp.setType("preonly")
ksp.getPC().setType("lu")
ksp.getPC().setFactorSolverType("mumps")
c1, w1 = time.process_time(), time.perf_counter()
its, ok = solver.solve(w)
c2, w2 = time.process_time(), time.perf_counter()
if not ok:
    sys.exit(f"fenicsx_channels: Newton did not converge in {its} iterations")

uh = w.sub(0).collapse()
flux = {name: float(fem.assemble_scalar(fem.form(ufl.inner(uh, n) * ds(TAGS[name])))) for name in ("inlet", "outlet")}

# fracfsi's P1 velocity on the same vertices: P1 dofs matched to the input points by coordinates
with h5py.File(FROUT, "r") as f:
    fr_pts = f["mesh/points"][:, :2]
    fr_u = f["fields/velocity"][:, :2]
V1 = fem.VectorFunctionSpace(msh, ("Lagrange", 1))
dist, idx = cKDTree(fr_pts).query(V1.tabulate_dof_coordinates()[:, :2])
scale = np.ptp(fr_pts, axis=0).max()
assert dist.max() < 1e-9 * scale, "fracfsi output points do not match the mesh vertices"
u_fr = fem.Function(V1)
u_fr.x.array[:] = fr_u[idx].ravel()
dx6 = ufl.dx(metadata={"quadrature_degree": 6})
e2 = fem.assemble_scalar(fem.form(ufl.inner(uh - u_fr, uh - u_fr) * dx6))
n2 = fem.assemble_scalar(fem.form(ufl.inner(uh, uh) * dx6))
# the same at the vertices (P2 evaluated there = P2 interpolated into P1): discrete l2
u_fx1 = fem.Function(V1)
u_fx1.interpolate(uh)
a, b = u_fx1.x.array.reshape(-1, 2), fr_u[idx]
print(json.dumps({
    "setup_cpu_s": c1 - c0, "setup_wall_s": w1 - w0, "solve_cpu_s": c2 - c1, "solve_wall_s": w2 - w1,
    "dofs": W.dofmap.index_map.size_global * W.dofmap.index_map_bs, "velocity_dofs": V0.dofmap.index_map.size_global * 2,
    "cells": msh.topology.index_map(2).size_global, "vertices": msh.topology.index_map(0).size_global,
    "newton": int(its), "converged": bool(ok), "residual0": float(r0), "flow_rate_inlet": flux["inlet"], "flow_rate_outlet": flux["outlet"],
    "rel_l2": float(np.sqrt(e2 / n2)), "rel_l2_vertices": float(np.linalg.norm(a - b) / np.linalg.norm(a)),
    "max_speed": float(np.sqrt((a ** 2).sum(1)).max())}))
