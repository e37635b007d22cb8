// Disc of radius 0.05 m centred at the origin, unstructured triangles, h = R/8.
R = 0.05; h = R / 8;
Point(1) = {0, 0, 0, h};
Point(2) = {R, 0, 0, h}; Point(3) = {0, R, 0, h}; Point(4) = {-R, 0, 0, h}; Point(5) = {0, -R, 0, h};
Circle(1) = {2, 1, 3}; Circle(2) = {3, 1, 4}; Circle(3) = {4, 1, 5}; Circle(4) = {5, 1, 2};
Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};
Point{1} In Surface{1};
Mesh.Algorithm = 6;
Mesh.RandomSeed = 1;
Physical Surface("disc") = {1};
Physical Curve("rim") = {1, 2, 3, 4};
