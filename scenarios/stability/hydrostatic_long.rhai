// Still water for 5 s: 0.3 m deep in a 0.4 m wide tank, 33,000 steps.
// Healthy: it stays still (rms speed under 1 cm/s at the end: kinetic
// energy under 1/2 M (0.01 m/s)^2 = 6e-3 J/m), density within 2 %, energy
// constant to 0.1 % (none gained), no particle through a wall.

let depth = 0.3;
let width = 0.4;
let g = 9.81;
let dx = param("dx", 0.015);

spacing(dx);
density(1000.0);
viscosity(1.0e-3);
gravity(0.0, -g);
sound_speed(10.0 * sqrt(2.0 * g * depth));
tank(width, depth + 0.1);
fluid_block(0.0, 0.0, width, depth);
run_until(param("t_end", 5.0));
output_every(0.02);

max_density_deviation(0.02);
max_energy_drift(0.001);
max_wall_penetration(0.5 * dx);
expect_final("kinetic_energy", 0.0, 0.5 * 1000.0 * depth * width * 0.01 * 0.01);
expect("ok");
