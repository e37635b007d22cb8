// Rock-joint direct shear in the geometry of Yang & Chiang (2000), as the thesis
// models it (section 7.3, reference case R5): a 100 mm joint with one saw tooth of
// height 5 mm and angle `angle` (15 deg: joint A) between two 40 mm halves. Only the
// tooth breaks; a 2 mm band under the joint carries the joint's lower face (its cells
// bonded by unbreakable springs: the joint needs a breakable side to have interfaces,
// two elastic regions share their nodes), the rest is elastic. Units: mm.
// Physical groups: surfaces "tooth", "band", "lower", "upper"; curves "joint" (the
// joint surface, pre-cracked in the scene), "bottom", "top".
angle = 15;            // tooth angle [deg]
height = 5;            // tooth height [mm]
L = 100; H = 40; band = 2;
tooth_size = 1;        // mesh size in the tooth [mm] (the thesis: 0.2)
size = 4;              // elsewhere
half = height / Tan(angle * Pi / 180);
Point(1) = {0, -H, 0, size};
Point(2) = {L, -H, 0, size};
Point(3) = {L, -band, 0, tooth_size * 2};
Point(4) = {0, -band, 0, tooth_size * 2};
Point(5) = {0, 0, 0, tooth_size * 2};
Point(6) = {L / 2 - half, 0, 0, tooth_size};
Point(7) = {L / 2, height, 0, tooth_size};
Point(8) = {L / 2 + half, 0, 0, tooth_size};
Point(9) = {L, 0, 0, tooth_size * 2};
Point(10) = {L, H + height, 0, size};
Point(11) = {0, H + height, 0, size};
Line(1) = {1, 2};   // bottom
Line(2) = {2, 3};
Line(3) = {3, 4};   // band / lower
Line(4) = {4, 1};
Line(5) = {4, 5};
Line(6) = {5, 6};   // joint, left flat
Line(7) = {6, 7};   // joint, tooth's left flank
Line(8) = {7, 8};   // joint, tooth's right flank
Line(9) = {8, 9};   // joint, right flat
Line(10) = {9, 3};
Line(11) = {6, 8};  // tooth base
Line(12) = {9, 10};
Line(13) = {10, 11}; // top
Line(14) = {11, 5};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};                        // lower
Curve Loop(2) = {-3, -10, -9, -11, -6, -5};
Plane Surface(2) = {2};                        // band
Curve Loop(3) = {11, -8, -7};
Plane Surface(3) = {3};                        // tooth
Curve Loop(4) = {6, 7, 8, 9, 12, 13, 14};
Plane Surface(4) = {4};                        // upper
Physical Surface("lower") = {1};
Physical Surface("band") = {2};
Physical Surface("tooth") = {3};
Physical Surface("upper") = {4};
Physical Curve("joint") = {6, 7, 8, 9};
Physical Curve("bottom") = {1};
Physical Curve("top") = {13};
Mesh.Algorithm = 5; // Delaunay: isotropic edge directions. Frontal-Delaunay (6) lines
                    // them up on 0/60/120 deg and cracks follow them (./cfm mesh-stats)
Mesh.RandomSeed = 1;
