// 2D channel [0,2]x[0,1], unstructured triangles, two surfaces: "fluid" (x < 1.5) and
// "rock" (x > 1.5). Boundary groups: inlet (x=0), outlet (x=2), walls (y=0 and y=1),
// top (y=1; every top line is also in "walls") and the unnamed group 42 on the interface x=1.5.
// Regenerate the .msh files with make_meshes.sh.
lc = 0.25;
Point(1) = {0, 0, 0, lc};
Point(2) = {1.5, 0, 0, lc};
Point(3) = {2, 0, 0, lc};
Point(4) = {2, 1, 0, lc};
Point(5) = {1.5, 1, 0, lc};
Point(6) = {0, 1, 0, lc};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 5};
Line(5) = {5, 6};
Line(6) = {6, 1};
Line(7) = {2, 5};
Curve Loop(1) = {1, 7, 5, 6};
Plane Surface(1) = {1};
Curve Loop(2) = {2, 3, 4, -7};
Plane Surface(2) = {2};
Physical Curve("inlet") = {6};
Physical Curve("outlet") = {3};
Physical Curve("walls") = {1, 2, 4, 5};
Physical Curve("top") = {4, 5};
Physical Curve(42) = {7};
Physical Surface("fluid") = {1};
Physical Surface("rock") = {2};
