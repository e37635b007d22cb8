// Square plate with an inclined centre slit for the Mode-I crack-direction check
// (tests/scenes/mode1_direction.sh, issue 10 item 6): W x W with a slit of length 2a
// through the centre at alpha to the x axis. Units: mm. Physical groups: surface
// "rock"; curves "edge" (the outline) and "slit" (embedded; its interfaces start
// broken). The slit is inclined so that its direction is not a line of a
// Frontal-Delaunay lattice (0/60/120 or 30/90/150 deg, set by the square's sides):
// a horizontal slit lies on such a line, or midway between two, where the crack
// runs straight on either mesh and the comparison would show nothing.
// Parameters (cfm: Mesh/Geometry parameters = Algorithm = 6, h = 0.44):
//   Algorithm  Gmsh's 2-D algorithm: 5 (Delaunay, isotropic edge directions, the
//              default) or 6 (Frontal-Delaunay), to compare;
//   h          the target edge length [mm]. alpha must match the load in plate.prm.
DefineConstant[ Algorithm = {5}, h = {0.4}, W = {20}, a = {3}, alpha = {15} ];
c = Cos(alpha * Pi / 180); s = Sin(alpha * Pi / 180);
Point(1) = {0, 0, 0, h};
Point(2) = {W, 0, 0, h};
Point(3) = {W, W, 0, h};
Point(4) = {0, W, 0, h};
Point(5) = {W/2 - a * c, W/2 - a * s, 0, h};
Point(6) = {W/2 + a * c, W/2 + a * s, 0, h};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Line(5) = {5, 6};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Curve{5} In Surface{1};
Mesh.Algorithm = Algorithm;
Mesh.RandomSeed = 1;
Physical Surface("rock") = {1};
Physical Curve("edge") = {1, 2, 3, 4};
Physical Curve("slit") = {5};
