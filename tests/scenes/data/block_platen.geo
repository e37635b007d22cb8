// A 20 x 40 mm block and, apart from it, a platen outline above it (curve "platen").
h = 2.5;
Point(1) = {0, 0, 0, h}; Point(2) = {20, 0, 0, h}; Point(3) = {20, 40, 0, h}; Point(4) = {0, 40, 0, h};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};
Point(5) = {-10, 40, 0, 5}; Point(6) = {30, 40, 0, 5}; Point(7) = {30, 50, 0, 5}; Point(8) = {-10, 50, 0, 5};
Line(5) = {5, 6}; Line(6) = {6, 7}; Line(7) = {7, 8}; Line(8) = {8, 5};
Physical Surface("body") = {1};
Physical Curve("bottom") = {1};
Physical Curve("platen") = {5, 6, 7, 8};
