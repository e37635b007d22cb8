// Three pieces [m]: a (bottom) and b (top) share the line "cut" (pre-cracked in
// cut_blocks.prm, so they are separate bodies), c stands apart. Curves on the
// outer edges: a_left, a_right, b_left, b_right.
h = 0.125;
Point(1) = {0, 0, 0, h}; Point(2) = {2, 0, 0, h}; Point(3) = {2, 1, 0, h};
Point(4) = {0, 1, 0, h}; Point(5) = {2, 2, 0, h}; Point(6) = {0, 2, 0, h};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Line(5) = {3, 5}; Line(6) = {5, 6}; Line(7) = {6, 4};
Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};
Curve Loop(2) = {-3, 5, 6, 7}; Plane Surface(2) = {2};
Point(7) = {2.5, 0, 0, h}; Point(8) = {3, 0, 0, h}; Point(9) = {3, 0.5, 0, h}; Point(10) = {2.5, 0.5, 0, h};
Line(8) = {7, 8}; Line(9) = {8, 9}; Line(10) = {9, 10}; Line(11) = {10, 7};
Curve Loop(3) = {8, 9, 10, 11}; Plane Surface(3) = {3};
Mesh.Algorithm = 6; Mesh.RandomSeed = 1;
Physical Surface("a") = {1}; Physical Surface("b") = {2}; Physical Surface("c") = {3};
Physical Curve("cut") = {3};
Physical Curve("a_left") = {4}; Physical Curve("a_right") = {2};
Physical Curve("b_left") = {7}; Physical Curve("b_right") = {5};
