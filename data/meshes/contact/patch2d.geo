// Contact patch test: two blocks [0,W]x[0,H1] (lower) and [0,W]x[H1+gap,H1+gap+H2] (upper), meshed
// independently (non-matching nodes on the common face). Unstructured P1 triangles.
//   gmsh -2 -format msh41 -setnumber h_lower 0.1 -setnumber h_upper 0.07 patch2d.geo -o patch2d.msh
If (!Exists(W)) W = 1; EndIf
If (!Exists(H1)) H1 = 0.5; EndIf
If (!Exists(H2)) H2 = 0.5; EndIf
If (!Exists(gap)) gap = 0; EndIf
If (!Exists(h_lower)) h_lower = 0.1; EndIf
If (!Exists(h_upper)) h_upper = 0.07; EndIf
Geometry.AutoCoherence = 0;  // keep the two bodies' coincident points apart: two bodies, no shared nodes

Point(1) = {0, 0, 0, h_lower};
Point(2) = {W, 0, 0, h_lower};
Point(3) = {W, H1, 0, h_lower};
Point(4) = {0, H1, 0, h_lower};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};

y0 = H1 + gap;
Point(5) = {0, y0, 0, h_upper};
Point(6) = {W, y0, 0, h_upper};
Point(7) = {W, y0 + H2, 0, h_upper};
Point(8) = {0, y0 + H2, 0, h_upper};
Line(5) = {5, 6};
Line(6) = {6, 7};
Line(7) = {7, 8};
Line(8) = {8, 5};
Curve Loop(2) = {5, 6, 7, 8};
Plane Surface(2) = {2};

Physical Surface("lower") = {1};
Physical Surface("upper") = {2};
Physical Curve("bottom") = {1};
Physical Curve("lower_top") = {3};
Physical Curve("upper_bottom") = {5};
Physical Curve("top") = {7};
Physical Curve("left") = {4, 8};
Physical Curve("right") = {2, 6};
