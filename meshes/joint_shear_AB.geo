// Rock-joint direct shear with several saw teeth (Yang & Chiang 2000; thesis 7.3,
// reference case R5): joint AB by default, a 15 deg tooth (A) centred at 25 mm and
// a 30 deg tooth (B) at 75 mm, both 5 mm high, on a 100 mm joint between two 40 mm
// halves. Yang & Chiang's figure (thesis Fig 7-1) gives the teeth, not their exact
// positions: here each sits in the middle of its half of the joint. Any set of
// teeth: list their angles and centres (the teeth must not overlap or touch the
// ends; the file stops with a message otherwise). The lower half moves in +x, so
// each tooth's right flank carries the load. `cfm reproduce R5` takes the steepest
// tooth (30 deg) for its Patton rows: other teeth need its table changed too.
// As meshes/joint_shear.geo (joint A): only the teeth break; a 2 mm band under
// the joint carries its lower face; the rest is elastic. Units: mm.
// Physical groups: surfaces "tooth", "band", "lower", "upper"; curves "joint",
// "bottom", "top".
angles[] = {15, 30};   // tooth angles [deg], from left to right
centres[] = {25, 75};  // tooth centres [mm]
height = 5;            // tooth height [mm]
L = 100; H = 40; band = 2;
tooth_size = 1;        // mesh size in the teeth [mm] (the thesis: 0.2)
size = 4;              // elsewhere
Point(1) = {0, -H, 0, size};
Point(2) = {L, -H, 0, size};
Point(3) = {L, -band, 0, tooth_size * 2};
Point(4) = {0, -band, 0, tooth_size * 2};
Point(5) = {0, 0, 0, tooth_size * 2};
Point(6) = {L, 0, 0, tooth_size * 2};
Point(7) = {L, H + height, 0, size};
Point(8) = {0, H + height, 0, size};
Line(1) = {1, 2};      // bottom
Line(2) = {2, 3};
Line(3) = {3, 4};      // band / lower
Line(4) = {4, 1};
Line(5) = {4, 5};
Line(6) = {6, 3};
Line(7) = {6, 7};
Line(8) = {7, 8};      // top
Line(9) = {8, 5};
joint[] = {};          // the joint surface from x = 0 to L
band_top[] = {};       // the band's upper edge: flats and tooth bases
teeth[] = {};
If (#angles[] != #centres[] || #angles[] < 1)
  Error("joint_shear_AB.geo: %g tooth angles but %g centres", #angles[], #centres[]);
  Exit;
EndIf
previous = 5; p = 10; l = 20;
right_end = 0;         // x of the previous tooth's right foot
For i In {0 : #angles[] - 1}
  If (angles[i] <= 0 || angles[i] >= 90)
    Error("joint_shear_AB.geo: tooth %g: angle %g deg is not in (0, 90)", i + 1, angles[i]);
    Exit;
  EndIf
  half = height / Tan(angles[i] * Pi / 180);
  // Each tooth needs a flat on both sides: sorted, apart, inside the joint.
  If (centres[i] - half <= right_end || centres[i] + half >= L)
    Error("joint_shear_AB.geo: tooth %g (centre %g mm, base %g mm) overlaps the previous tooth or an end of the %g mm joint", i + 1, centres[i], 2 * half, L);
    Exit;
  EndIf
  right_end = centres[i] + half;
  Point(p) = {centres[i] - half, 0, 0, tooth_size};
  Point(p + 1) = {centres[i], height, 0, tooth_size};
  Point(p + 2) = {centres[i] + half, 0, 0, tooth_size};
  Line(l) = {previous, p};         // flat before the tooth
  Line(l + 1) = {p, p + 1};        // left flank
  Line(l + 2) = {p + 1, p + 2};    // right flank
  Line(l + 3) = {p, p + 2};        // base
  Curve Loop(100 + i) = {l + 3, -(l + 2), -(l + 1)};
  Plane Surface(100 + i) = {100 + i};
  teeth[] += {100 + i};
  joint[] += {l, l + 1, l + 2};
  band_top[] += {l, l + 3};
  previous = p + 2; p += 3; l += 4;
EndFor
Line(l) = {previous, 6};           // flat after the last tooth
joint[] += {l};
band_top[] += {l};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};                          // lower
Curve Loop(2) = {5, band_top[], 6, 3};
Plane Surface(2) = {2};                          // band
Curve Loop(3) = {joint[], 7, 8, 9};
Plane Surface(3) = {3};                          // upper
Physical Surface("lower") = {1};
Physical Surface("band") = {2};
Physical Surface("tooth") = {teeth[]};
Physical Surface("upper") = {3};
Physical Curve("joint") = {joint[]};
Physical Curve("bottom") = {1};
Physical Curve("top") = {8};
Mesh.Algorithm = 5; // Delaunay: isotropic edge directions. Frontal-Delaunay (6) lines
                    // them up on 0/60/120 deg and cracks follow them (./cfm mesh-stats)
Mesh.RandomSeed = 1;
