// Compression specimen 30 x 70 mm (thesis 6.3, Transjurane sandstone): the
// thesis's cylinder of diameter 30 mm, modelled in plane strain. Units: mm.
// The platens are tools in the scene, not part of the mesh.
W = 30; H = 70;
Point(1) = {0, 0, 0}; Point(2) = {W, 0, 0}; Point(3) = {W, H, 0}; Point(4) = {0, H, 0};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Physical Surface("rock") = {1};
Physical Curve("bottom") = {1};
Physical Curve("right") = {2};
Physical Curve("top") = {3};
Physical Curve("left") = {4};
