// A dam break hitting a wall: a water column a = 0.1 m wide and 2a high
// at the back wall of a tank 3a wide, released at t = 0. The front,
// running at about 2 sqrt(g 2a) = 2.8 m/s, strikes the far wall near
// t = 0.2 s, runs up it and falls back. The water-hammer density jump is
// u/c, so c = 60 m/s (20 times the front's speed) keeps it near 5 %;
// Fourtakas delta-SPH keeps the impact's density noise down.
// Healthy, with every boundary model: no fluid particle more than dx/4
// beyond a wall face (a quarter of the way to the wall's first particle
// row), density within 10 %, no energy gained.

let a = 0.1;
let g = 9.81;
let dx = param("dx", 0.005);
let model = param("boundary", "adami");

spacing(dx);
density(1000.0);
viscosity(1.0e-3);
gravity(0.0, -g);
sound_speed(param("c", 60.0));
density_diffusion("fourtakas", 0.1);
boundary(model);
tank(3.0 * a, 5.0 * a);                     // the run-up's bulk stays below the top; its jet can land on a wall's top
fluid_block(0.0, 0.0, a, 2.0 * a);
run_until(param("t_end", 0.6));
output_every(0.005);
probe("front");

max_density_deviation(0.1);
max_energy_drift(0.01);
max_wall_penetration(0.25 * dx);

variant(#{ name: "dbc", set: #{ boundary: "dbc" } });
variant(#{ name: "adami", set: #{ boundary: "adami" } });
variant(#{ name: "mdbc", set: #{ boundary: "mdbc" } });
