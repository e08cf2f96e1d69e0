// Still water at rest in a tank: the pressure must stay hydrostatic,
// p = rho0 g (H - y), and the water must stay still.

let depth = param("depth", 0.3);            // m, water depth H
let width = param("width", 0.4);            // m
let dx = param("dx", 0.01);                 // m
let t_end = param("t_end", 2.0);            // s
let g = 9.81;

spacing(dx);
kernel(param("kernel", "gaussian"), param("h_over_dx", 1.2));

density(1000.0);
viscosity(param("mu", 1.0e-3));
gravity(0.0, -g);
// Ten times the speed a particle reaches falling through the whole depth.
sound_speed(param("c", 10.0 * sqrt(2.0 * g * depth)));
eos(param("eos", "linear"));
let diffusion = param("density_diffusion", "none");   // "none", "molteni" or "fourtakas" (delta-SPH)
let delta = param("delta", 0.1);                      // delta-SPH coefficient
if diffusion != "none" { density_diffusion(diffusion, delta); }

// The boundary model of the walls and bodies (docs/method.md §3, §8):
// "dbc" (the seed's dynamic boundary particles), "adami" or "mdbc".
boundary(param("boundary", "dbc"));
tank(width, depth + 0.1);
fluid_block(0.0, 0.0, width, depth);

run_until(t_end);
output_every(param("output_every", 0.01));
cfl(param("cfl", 0.2));
snapshots([t_end]);

// Pressure at mid-width at three heights: expected rho0 g (H - y).
pressure_probe("p_bottom", 0.5 * width, 0.05 * depth);
pressure_probe("p_middle", 0.5 * width, 0.5 * depth);
pressure_probe("p_top", 0.5 * width, 0.9 * depth);
