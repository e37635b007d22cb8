// Two unit squares [cm] 0.2 mm apart, the right one 0.3 higher: surfaces "a"
// (left, at rest) and "b" (right, thrown at "a"); curve "ground" under "a".
h = 0.125;
Point(1) = {0, 0, 0, h}; Point(2) = {1, 0, 0, h}; Point(3) = {1, 1, 0, h}; Point(4) = {0, 1, 0, h};
Point(5) = {1.02, 0.3, 0, h}; Point(6) = {2.02, 0.3, 0, h}; Point(7) = {2.02, 1.3, 0, h};
Point(8) = {1.02, 1.3, 0, h};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Line(5) = {5, 6}; Line(6) = {6, 7}; Line(7) = {7, 8}; Line(8) = {8, 5};
Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};
Curve Loop(2) = {5, 6, 7, 8}; Plane Surface(2) = {2};
Mesh.Algorithm = 6; Mesh.RandomSeed = 1;
Physical Surface("a") = {1}; Physical Surface("b") = {2};
Physical Curve("ground") = {1};
