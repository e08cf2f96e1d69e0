// A steel cylinder (7800 kg/m^3, D = 0.11 m) entering calm water at
// 20 m/s. The water-hammer density jump is u/c, so c = 400 m/s keeps it
// near 5 %; the acoustic limit holds dt near 6 microseconds.
// Healthy: density within 10 %, no energy gained, no particle through a
// wall, and the body still going down at the end, slowed by the water
// (faster than half its entry speed, no faster than free fall).

let r = 0.055;                              // m
let g = 9.81;
let v0 = 20.0;                              // m/s
let t_end = param("t_end", 0.015);          // s: about 0.3 m of travel
let dx = param("dx", 0.01);

spacing(dx);
density(1000.0);
viscosity(1.0e-3);
gravity(0.0, -g);
sound_speed(param("c", 20.0 * v0));
tank(-0.5, -0.6, 0.5, 0.2);
fluid_block(-0.5, -0.6, 0.5, 0.0);
body(#{ shape: "circle", radius: r, x: 0.0, y: r, density: 7800.0, vy: -v0 });
run_until(t_end);
output_every(0.00025);
probe("penetration_depth");

max_density_deviation(0.1);
max_energy_drift(0.01);
max_wall_penetration(0.5 * dx);
expect_final("body_vy", -(v0 + g * t_end), -0.5 * v0);
expect("ok");
