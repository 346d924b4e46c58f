// DFG benchmark cylinder (Schaefer & Turek 1996): disc of diameter D = 0.1 m centred at (0.2, 0.2),
// the immersed solid of the cut-cell DFG 2D-1 / 2D-2 runs (tests/fluid/test_cut_dfg.py, docs/fluid.md).
// The boundary is a regular polygon of N = 4 (n - 1) = 256 segments with its vertices on the circle:
// area error 1 - sin(2 pi/N) / (2 pi/N) = 1.0e-4, perimeter error 2.5e-5.
// Triangles inside (region "cylinder"): gmsh -2 dfg_cylinder.geo -format msh22 -o dfg_cylinder.msh
n = 65;
xc = 0.2; yc = 0.2; r = 0.05;
lc = 2 * Pi * r / (4 * (n - 1));
Point(1) = {xc, yc, 0, 8 * lc};
Point(2) = {xc + r, yc, 0, lc};
Point(3) = {xc, yc + r, 0, lc};
Point(4) = {xc - r, yc, 0, lc};
Point(5) = {xc, yc - r, 0, lc};
Circle(1) = {2, 1, 3};
Circle(2) = {3, 1, 4};
Circle(3) = {4, 1, 5};
Circle(4) = {5, 1, 2};
Transfinite Curve{1, 2, 3, 4} = n;
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Mesh.CharacteristicLengthExtendFromBoundary = 0;
Physical Curve("wall") = {1, 2, 3, 4};
Physical Surface("cylinder") = {1};
