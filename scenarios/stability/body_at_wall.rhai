// A body touching a wall: a cylinder (1500 kg/m^3, D = 0.08 m) released at
// rest against the left wall at mid-depth sinks into the corner and stays
// there. "Against": its surface is the contact film (dx/2,
// docs/method.md §4) from the wall's face, where a contact starts.
// Healthy: no fluid or body particle more than dx/2 beyond a wall, density
// within 5 %, no energy gained; at the end it rests on the floor: centre
// between R - dx/2 and R + 2 dx above it (the contact film holds it dx/2
// above), speed under 5 cm/s.

let r = 0.04;
let g = 9.81;
let dx = param("dx", 0.01);

spacing(dx);
density(1000.0);
viscosity(1.0e-3);
gravity(0.0, -g);
sound_speed(10.0 * sqrt(2.0 * g * 0.3));
tank(0.4, 0.4);
fluid_block(0.0, 0.0, 0.4, 0.3);
body(#{ shape: "circle", radius: r, x: r + 0.5 * dx, y: 0.15, density: 1500.0 });
run_until(param("t_end", 1.0));
output_every(0.005);

max_density_deviation(0.05);
max_energy_drift(0.01);
max_wall_penetration(0.5 * dx);
expect_final("body_y", r - 0.5 * dx, r + 2.0 * dx);
expect_final("body_vy", -0.05, 0.05);
expect("ok");
