// Double-tooth rock joint, 100 x 100 mm: a lower block with two teeth (10 mm high,
// 50 mm wavelength) and an upper block seated on them. Units: mm. Physical groups:
// surface "rock"; curves "bottom", "top", "left_upper", "joint" (the joint: its
// interfaces start broken, so the blocks are held only by compression and friction).
h = 4;        // target edge length [mm]
Point(1) = {0, 0, 0, h};
Point(2) = {100, 0, 0, h};
Point(3) = {100, 50, 0, h};
Point(4) = {75, 60, 0, h};
Point(5) = {50, 50, 0, h};
Point(6) = {25, 60, 0, h};
Point(7) = {0, 50, 0, h};
Point(8) = {100, 100, 0, h};
Point(9) = {0, 100, 0, h};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 5};
Line(5) = {5, 6};
Line(6) = {6, 7};
Line(7) = {7, 1};
Line(8) = {3, 8};
Line(9) = {8, 9};
Line(10) = {9, 7};
Curve Loop(1) = {1, 2, 3, 4, 5, 6, 7};
Curve Loop(2) = {8, 9, 10, -6, -5, -4, -3};
Plane Surface(1) = {1};
Plane Surface(2) = {2};
Mesh.Algorithm = 5; // Delaunay: isotropic edge directions. Frontal-Delaunay (6) lines
                    // them up on 0/60/120 deg and cracks follow them (./cfm mesh-stats)
Mesh.RandomSeed = 1;
Physical Surface("rock") = {1, 2};
Physical Curve("bottom") = {1};
Physical Curve("top") = {9};
Physical Curve("left_upper") = {10};
Physical Curve("joint") = {3, 4, 5, 6};
