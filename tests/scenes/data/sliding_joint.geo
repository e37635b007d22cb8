// Two blocks 60 x 10 mm on a flat joint (tests/scenes/sliding_joint.sh): the lower
// one breakable (its cells bonded by unbreakable springs), the upper one elastic,
// the joint between them pre-cracked. Mesh size 2 mm. Units: mm.
L = 60; H = 10; lc = 2;
Point(1) = {0, 0, 0, lc}; Point(2) = {L, 0, 0, lc}; Point(3) = {L, H, 0, lc}; Point(4) = {0, H, 0, lc};
Point(5) = {L, 2 * H, 0, lc}; Point(6) = {0, 2 * H, 0, lc};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Line(5) = {3, 5}; Line(6) = {5, 6}; Line(7) = {6, 4};
Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};
Curve Loop(2) = {-3, 5, 6, 7}; Plane Surface(2) = {2};
Physical Surface("lower") = {1};
Physical Surface("upper") = {2};
Physical Curve("base") = {1};
Physical Curve("joint") = {3};
Physical Curve("cap") = {6};
