#!/usr/bin/env bash
# Regenerate the test meshes of data/meshes from their .geo files with the gmsh CLI:
# NAME_v22.msh (MSH 2.2 ASCII), NAME_v22bin.msh (MSH 2.2 binary), NAME_v41.msh (MSH 4.1 ASCII),
# NAME_v41bin.msh (MSH 4.1 binary).
# tests/io/test_gmsh_reader.cpp asserts the counts of the files made by gmsh 4.8.4 (Debian 12);
# a different gmsh may mesh the unstructured cases (channel2d_tri, box3d_tet) differently.
set -euo pipefail
cd "$(dirname "$0")"
for geo in channel2d_tri channel2d_quad box3d_hex box3d_tet; do
  case $geo in channel2d_*) d=2 ;; *) d=3 ;; esac
  gmsh -$d -v 1 "$geo.geo" -format msh22 -o "${geo}_v22.msh"
  gmsh -$d -v 1 "$geo.geo" -format msh22 -bin -o "${geo}_v22bin.msh"
  gmsh -$d -v 1 "$geo.geo" -format msh41 -o "${geo}_v41.msh"
  gmsh -$d -v 1 "$geo.geo" -format msh41 -bin -o "${geo}_v41bin.msh"
done
