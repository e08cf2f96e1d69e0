// Too compressible: the same collapse with a sound speed of only 3 times
// the flow speed. Eq. 8 asks for at least 10 times, so that density varies
// by about 1 %; at Mach 1/3 the column is compressed by rho0 g 2a / c^2 =
// 5 % at rest already and the surge compresses it further. The run must be
// reported unstable by the density bound, not carry on with a gas.

let a = 0.1;                                // m, column width
let g = 9.81;
let u = sqrt(2.0 * g * 2.0 * a);            // m/s
let dx = param("dx", 0.005);

spacing(dx);
density(1000.0);
viscosity(1.0e-3);
gravity(0.0, -g);
sound_speed(param("c", 3.0 * u));
tank(3.0 * a, 3.0 * a);
fluid_block(0.0, 0.0, a, 2.0 * a);
run_until(param("t_end", 0.3));
output_every(0.001);

max_density_deviation(0.1);                 // the default: a sign of breakdown
max_wall_penetration(0.5 * dx);
expect("unstable", "density deviation");
