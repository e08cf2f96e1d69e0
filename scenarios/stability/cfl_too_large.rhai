// A Courant number far too large: cfl(2.5) makes dt = 2.5 h / c, beyond
// the leapfrog's acoustic limit (about 2 / omega_max, omega_max ~ c pi / dx).
// The run must be stopped with a diagnosis at the first sign (a density,
// escape or non-finite state), not explode silently.

let a = 0.1;
let g = 9.81;
let dx = param("dx", 0.005);

spacing(dx);
density(1000.0);
viscosity(1.0e-3);
gravity(0.0, -g);
sound_speed(10.0 * sqrt(2.0 * g * 2.0 * a));
cfl(param("cfl", 2.5));
tank(3.0 * a, 3.0 * a);
fluid_block(0.0, 0.0, a, 2.0 * a);
run_until(param("t_end", 0.2));
output_every(0.001);

max_wall_penetration(0.5 * dx);
expect("unstable");
