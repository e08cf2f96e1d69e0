// A disordered start: still water with every particle moved off its
// lattice site by up to 20 % of dx in x and y (densities stay
// hydrostatic). The disorder drives pressure noise that viscosity must damp.
// Healthy: no energy gained beyond 1 %, density within 5 %, no particle
// through a wall, and after 1 s the rms speed under 5 cm/s.

let depth = 0.3;
let width = 0.4;
let g = 9.81;
let dx = param("dx", 0.01);

spacing(dx);
density(1000.0);
viscosity(1.0e-3);
gravity(0.0, -g);
sound_speed(10.0 * sqrt(2.0 * g * depth));
tank(width, depth + 0.1);
fluid_block(0.0, 0.0, width, depth);
jitter(param("jitter", 0.2), 7);
run_until(param("t_end", 1.0));
output_every(0.01);

max_density_deviation(0.05);
max_energy_drift(0.01);
max_wall_penetration(0.5 * dx);
expect_final("kinetic_energy", 0.0, 0.5 * 1000.0 * depth * width * 0.05 * 0.05);
expect("ok");
