// 3D contact patch test: two boxes [0,W]^2 x [0,H1] (lower) and [0,W]^2 x [H1+gap, H1+gap+H2] (upper),
// meshed independently (non-matching nodes on the common face). P1 tetrahedra.
//   gmsh -3 -format msh41 -setnumber h_lower 0.25 -setnumber h_upper 0.2 patch3d.geo -o patch3d.msh
SetFactory("OpenCASCADE");
If (!Exists(W)) W = 1; EndIf
If (!Exists(H1)) H1 = 0.5; EndIf
If (!Exists(H2)) H2 = 0.5; EndIf
If (!Exists(gap)) gap = 0; EndIf
If (!Exists(h_lower)) h_lower = 0.25; EndIf
If (!Exists(h_upper)) h_upper = 0.2; EndIf
y0 = H1 + gap;
Box(1) = {0, 0, 0, W, H1, W};
Box(2) = {0, y0, 0, W, H2, W};
MeshSize{PointsOf{Volume{1};}} = h_lower;
MeshSize{PointsOf{Volume{2};}} = h_upper;
// OpenCASCADE numbers the faces of a box x-min, x-max, y-min, y-max, z-min, z-max
Physical Volume("lower") = {1};
Physical Volume("upper") = {2};
Physical Surface("bottom") = {3};
Physical Surface("lower_top") = {4};
Physical Surface("upper_bottom") = {9};
Physical Surface("top") = {10};
Physical Surface("left") = {1, 7};
Physical Surface("front") = {5, 11};
