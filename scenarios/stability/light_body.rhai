// A very light cylinder (50 kg/m^3, D = 0.11 m) hitting the water at
// 2 m/s. Buoyancy is twenty times its weight: it must be thrown back up
// (bounce) and come to float with about 5 % of its area under water, its
// centre about 1 cm below R above the surface (y = 0.045 m).
// The impact compresses the water by about u/c (water hammer): c = 40 m/s
// keeps that near 5 %, as in the steel case.
// Healthy: density within 10 %, no energy gained, no particle through a
// wall; the body moves up at 0.3 m/s or more at some time, and after 1.5 s
// it floats: centre between 2 and 7 cm above the undisturbed surface, at
// rest within 0.1 m/s.

let r = 0.055;
let g = 9.81;
let dx = param("dx", 0.01);

spacing(dx);
density(1000.0);
viscosity(1.0e-3);
gravity(0.0, -g);
sound_speed(param("c", 40.0));
tank(-0.4, -0.3, 0.4, 0.3);
fluid_block(-0.4, -0.3, 0.4, 0.0);
body(#{ shape: "circle", radius: r, x: 0.0, y: r, density: 50.0, vy: -2.0 });
run_until(param("t_end", 1.5));
output_every(0.005);

max_density_deviation(0.1);
max_energy_drift(0.01);
max_wall_penetration(0.5 * dx);
expect_max("body_vy", 0.3, 100.0);
expect_final("body_y", 0.02, 0.07);
expect_final("body_vy", -0.1, 0.1);
expect("ok");
