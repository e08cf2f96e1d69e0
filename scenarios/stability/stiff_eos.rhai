// Stiff equation of state: a dam break whose sound speed is 100 times the
// flow speed. A 0.1 m wide, 0.2 m high column collapses; the fastest water
// moves at about sqrt(2 g 2a) = 2 m/s, so c = 200 m/s and the acoustic
// limit holds dt near 6 microseconds (17,000 steps for 0.1 s).
// Healthy: the density stays within 2 % (the impact on the far wall is the
// peak, u/c = 1 %), no energy is gained, no particle passes a wall.

let a = 0.1;                                // m, column width
let g = 9.81;
let u = sqrt(2.0 * g * 2.0 * a);            // m/s, the flow speed scale
let dx = param("dx", 0.005);

spacing(dx);
density(1000.0);
viscosity(1.0e-3);
gravity(0.0, -g);
sound_speed(param("c", 100.0 * u));
tank(3.0 * a, 3.0 * a);
fluid_block(0.0, 0.0, a, 2.0 * a);
run_until(param("t_end", 0.1));
output_every(0.001);

max_density_deviation(0.02);
max_energy_drift(0.01);
max_wall_penetration(0.5 * dx);
expect("ok");
