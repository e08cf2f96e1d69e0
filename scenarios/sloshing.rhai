// Linear sloshing in a rectangular tank: a tank L = 1 m long with water
// h = 0.5 m deep is shaken horizontally near its first natural frequency
// for two periods, x_tank(t) = A/2 (1 - cos(omega t)) (it starts and ends
// at rest where it began), then held still. The free surface at both
// walls then oscillates freely; its frequency is compared with the first
// linear mode, omega_1^2 = g k_1 tanh(k_1 h), k_1 = pi / L
// (../shared/method.md §9), and its damping reported.
// The run is in the tank's frame; origin at the left wall on the still
// surface, y up.

let length = 1.0;                           // m
let depth = 0.5;                            // m
let g = 9.81;
let k1 = PI() / length;
let omega1 = sqrt(g * k1 * (exp(2.0 * k1 * depth) - 1.0) / (exp(2.0 * k1 * depth) + 1.0));
let f1 = omega1 / (2.0 * PI());             // 0.8461 Hz
let period = 1.0 / f1;

let dx = param("dx", 0.02);                 // m (L/dx = 50)
let amplitude = param("amplitude", 0.004);  // m, A: the tank's stroke
let shake = 2.0 * period;                   // s of shaking, then still
let t_end = param("t_end", shake + 7.0 * period);

spacing(dx);
kernel(param("kernel", "gaussian"), param("h_over_dx", 1.2));
density(1000.0);
viscosity(param("mu", 1.0e-3));
gravity(0.0, -g);
// Ten times the free-fall speed through the depth (the flow itself is
// far slower, some cm/s).
sound_speed(param("c", 10.0 * sqrt(2.0 * g * depth)));
eos("linear");
density_diffusion(param("density_diffusion", "fourtakas"), param("delta", 0.1));

// The boundary model of the walls (docs/method.md §3, §8): "dbc", "adami"
// or "mdbc".
boundary(param("boundary", "adami"));
tank(0.0, -depth, length, 0.3);
fluid_block(0.0, -depth, length, 0.0);

let w = omega1 * param("forcing_over_omega1", 1.0);
tank_motion(#{ x: |t| if t < shake { 0.5 * amplitude * (1.0 - cos(w * t)) } else { 0.0 } });

run_until(t_end);
output_every(param("output_every", 0.01));
vtk_every(param("vtk_every", 0.5));
cfl(param("cfl", 0.2));

// The surface at the walls: the depth of water there, read with a
// kernel of 2 dx corrected for the wall (probe::surface_elevation).
surface_elevation("eta_left", 0.0);
surface_elevation("eta_right", length);

// The free oscillation from half a period after the shaking stops.
compare_frequency(#{ column: "eta_left", from: shake + 0.5 * period, theory_hz: f1,
                     reference: "linear first mode" });
compare_frequency(#{ column: "eta_right", from: shake + 0.5 * period, theory_hz: f1,
                     reference: "linear first mode" });
