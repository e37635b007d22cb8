// Plate 40 x 20 mm with a 5 mm slit on the centre line from the left edge.
// Units: mm. Physical groups: surface "rock"; curves "top", "bottom", "left",
// "right", and "slit" (embedded; its interfaces start broken).
h = 0.4;      // target edge length [mm]
L = 40; H = 20; a = 5;
Point(1) = {0, 0, 0, h};
Point(2) = {L, 0, 0, h};
Point(3) = {L, H, 0, h};
Point(4) = {0, H, 0, h};
Point(5) = {0, H/2, 0, h};
Point(6) = {a, H/2, 0, h};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 5};
Line(5) = {5, 1};
Line(6) = {5, 6};
Curve Loop(1) = {1, 2, 3, 4, 5};
Plane Surface(1) = {1};
Curve{6} In Surface{1};
Mesh.Algorithm = 5; // Delaunay: isotropic edge directions. Frontal-Delaunay (6) lines
                    // them up on 0/60/120 deg and cracks follow them (./cfm mesh-stats)
Mesh.RandomSeed = 1;
Physical Surface("rock") = {1};
Physical Curve("bottom") = {1};
Physical Curve("right") = {2};
Physical Curve("top") = {3};
Physical Curve("left") = {4, 5};
Physical Curve("slit") = {6};
