// Viscosity 1000 times water's (mu = 1 Pa s, nu = 1e-3 m^2/s) in a column
// small enough that the viscous limit on dt, cfl h^2 / (2 nu), is below the
// acoustic one, cfl h / c: a 5 mm wide, 10 mm high column at dx = 0.25 mm.
// Healthy: the flow creeps, no energy is gained (viscosity only takes),
// density within 3 %, no particle through a wall, and the step the run
// ends with is the viscous limit itself.

let a = 0.005;                              // m, column width
let g = 9.81;
let mu = param("mu", 1.0);                  // Pa s
let dx = param("dx", 0.00025);
let cfl_number = 0.2;
let h = 1.2 * dx;
let nu = mu / 1000.0;
let viscous_dt = 0.5 * cfl_number * h * h / nu;

spacing(dx);
kernel("gaussian", 1.2);
density(1000.0);
viscosity(mu);
gravity(0.0, -g);
sound_speed(10.0 * sqrt(2.0 * g * 2.0 * a));   // 4.4 m/s
cfl(cfl_number);
tank(4.0 * a, 3.0 * a);
fluid_block(0.0, 0.0, a, 2.0 * a);
run_until(param("t_end", 0.05));
output_every(0.0005);

max_density_deviation(0.03);
max_energy_drift(0.001);
max_wall_penetration(0.5 * dx);
expect_final("dt", 0.999 * viscous_dt, 1.001 * viscous_dt);
expect("ok");
