// 2D Hertz contact (plane strain): a half-cylinder of radius R (flat face up, region "cylinder") on a
// block [-L,L]x[-D,0] (region "block"), touching at the origin; meshes refined to h_contact within
// r_fine of the contact point and graded to h_far. Unstructured P1 triangles, non-matching interface.
//   gmsh -2 -format msh41 -setnumber h_contact 0.01 hertz2d.geo -o hertz2d.msh
If (!Exists(R)) R = 1; EndIf
If (!Exists(L)) L = 2; EndIf
If (!Exists(D)) D = 2; EndIf
If (!Exists(h_contact)) h_contact = 0.01; EndIf
If (!Exists(h_far)) h_far = 0.2; EndIf
If (!Exists(r_fine)) r_fine = 0.2; EndIf
Geometry.AutoCoherence = 0;

// block
Point(1) = {-L, -D, 0, h_far};
Point(2) = {L, -D, 0, h_far};
Point(3) = {L, 0, 0, h_far};
Point(4) = {0, 0, 0, h_contact};
Point(5) = {-L, 0, 0, h_far};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 5};
Line(5) = {5, 1};
Curve Loop(1) = {1, 2, 3, 4, 5};
Plane Surface(1) = {1};

// half-cylinder: centre (0, R), arc through the origin, flat top y = R
Point(11) = {0, R, 0, h_far};
Point(12) = {-R, R, 0, h_far};
Point(13) = {0, 0, 0, h_contact};
Point(14) = {R, R, 0, h_far};
Circle(11) = {12, 11, 13};
Circle(12) = {13, 11, 14};
Line(13) = {14, 12};
Curve Loop(2) = {11, 12, 13};
Plane Surface(2) = {2};

// refinement about the contact point
Field[1] = Distance;
Field[1].PointsList = {4, 13};
Field[2] = Threshold;
Field[2].InField = 1;
Field[2].SizeMin = h_contact;
Field[2].SizeMax = h_far;
Field[2].DistMin = r_fine;
Field[2].DistMax = r_fine + 20 * (h_far - h_contact);
Background Field = 2;
Mesh.MeshSizeExtendFromBoundary = 0;
Mesh.MeshSizeFromPoints = 0;
Mesh.MeshSizeFromCurvature = 0;

Physical Surface("block") = {1};
Physical Surface("cylinder") = {2};
Physical Curve("bottom") = {1};
Physical Curve("block_top") = {3, 4};
Physical Curve("block_sides") = {2, 5};
Physical Curve("cylinder_surface") = {11, 12};
Physical Curve("top") = {13};
