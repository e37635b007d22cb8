// The pre-strained PMMA strip of thesis chapter 8 (Shioya & Zhou 1995; R6):
// plate L x H with a slit of length a on the centre line from the left edge.
// Units: mm. Physical groups: surfaces "upper" and "lower" (the halves), curves
// "top", "bottom", "left", "right", "slit" (the pre-cracked part of the centre
// line) and "ligament" (the rest of it). An `Interface upper-lower` puts interface
// points on the whole centre line (the slit's start broken).
//
// Parameters (cfm: Mesh/Geometry parameters = N = 10, Structured = 1):
//   N          squares per mm (Structured = 1) or edges per mm (Structured = 0);
//              the thesis's mesh: right isosceles triangles with hypotenuse 0.1 mm,
//              about N = 14 (squares of 1/14 mm, hypotenuse 0.101 mm, 200,704 cells).
//   Structured 1: the thesis's structured mesh, squares split into two right
//              isosceles triangles with alternating diagonals; 0: an unstructured
//              Delaunay mesh of edge 1.075/N (the same number of cells), isotropic.
DefineConstant[ N = {4}, Structured = {1}, L = {32}, H = {16}, a = {4} ];
Point(1) = {0, 0, 0};
Point(2) = {L, 0, 0};
Point(3) = {L, H/2, 0};
Point(4) = {L, H, 0};
Point(5) = {0, H, 0};
Point(6) = {0, H/2, 0};
Point(7) = {a, H/2, 0};
Line(1) = {1, 2};   // bottom
Line(2) = {2, 3};   // right, lower half
Line(3) = {3, 4};   // right, upper half
Line(4) = {4, 5};   // top
Line(5) = {5, 6};   // left, upper half
Line(6) = {6, 1};   // left, lower half
Line(7) = {6, 7};   // slit
Line(8) = {7, 3};   // ligament
Curve Loop(1) = {1, 2, -8, -7, 6};
Plane Surface(1) = {1};
Curve Loop(2) = {7, 8, 3, 4, 5};
Plane Surface(2) = {2};
If (Structured)
  Transfinite Curve{1, 4} = Round(N * L) + 1;
  Transfinite Curve{7} = Round(N * a) + 1;
  Transfinite Curve{8} = Round(N * L) - Round(N * a) + 1;
  Transfinite Curve{2, 3, 5, 6} = Round(N * H / 2) + 1;
  Transfinite Surface{1} = {1, 2, 3, 6} Alternate;
  Transfinite Surface{2} = {6, 3, 4, 5} Alternate;
Else
  h = 1.075 / N;
  MeshSize{:} = h;
  Mesh.MeshSizeExtendFromBoundary = 1;
  Mesh.Algorithm = 5; // Delaunay: isotropic edge directions (Frontal-Delaunay aligns them)
  Mesh.RandomSeed = 1;
EndIf
Physical Surface("lower") = {1};
Physical Surface("upper") = {2};
Physical Curve("bottom") = {1};
Physical Curve("right") = {2, 3};
Physical Curve("top") = {4};
Physical Curve("left") = {5, 6};
Physical Curve("slit") = {7};
Physical Curve("ligament") = {8};
