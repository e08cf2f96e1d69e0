// A piston wavemaker in a flume: a vertical paddle at the left end of a
// flume d = 0.25 m deep moves horizontally with stroke S (its full
// excursion), x_p(t) = (S/2) r(t) sin(omega t), the amplitude ramped up
// over the first period, r(t) = (1 - cos(pi t / T))/2, then held at 1.
// The wave height at a probe before the reflection from the far wall
// returns is compared with Biesel's linear transfer function
// (docs/method.md eqs. 9.4-9.5, ../shared/method.md §9):
//   omega^2 = g k tanh(k d),   H / S = 2 (cosh 2kd - 1) / (sinh 2kd + 2kd).
// Origin at the paddle's mean face on the still surface; y up.
//
// The numbers (kd = 1):
//   k = 4 /m, wave length L = 2 pi / k = 1.571 m (6.3 depths),
//   omega = 5.467 rad/s, period T = 1.149 s, phase speed 1.367 m/s,
//   group velocity cg = (omega / k) (1 + 2kd / sinh 2kd) / 2 = 1.060 m/s,
//   H / S = 0.9818, so S = 0.03 m gives H = 0.02945 m:
//   steepness H / L = 0.019, ka = 0.059, Ursell number H L^2 / d^3 = 4.6
//   (linear theory holds; Stokes' bound second harmonic, about 6 % of the
//   amplitude here, moves crest and trough alike and leaves H alone).
// The probe is 2 d = 0.5 m from the paddle: the paddle's evanescent
// modes decay as exp(-k_1 x), the first with k_1 d = 2.883
// (omega^2 = -g k_1 tan(k_1 d)), to 0.3 % there.
// The time window, from group velocity:
//   from t0 = T + x_probe / cg = 1.149 + 0.472 = 1.62 s: the end of the
//     ramp, travelling at cg, has passed the probe (the waves there are
//     at their full height after it);
//   to t1 = (2 l - x_probe) / cg - T / 2 = 7.07 - 0.57 = 6.50 s, with a
//     flume l = 4 m long: the first of the waves, starting at t = 0,
//     reflected by the far wall, reaches the probe at (2 l - x_probe) / cg,
//     and then at no height yet (the ramp); half a period more is kept
//     clear for the part of the train ahead of its group front.
//   So 4.9 s, 4.2 periods: three whole waves between zero up-crossings
//   whatever their phase (3.6 periods, with l = 3.6 m, held only two).
//   Measured (dx = 0.04 m, adami): against the same run in a 7 m flume
//   the probe's series departs beyond the run-to-run noise (about 1 mm)
//   after t = 6.1 s, so the reflection's forerunners come some 1 s ahead
//   of the group-velocity estimate; the three waves counted end at the
//   up-crossing at 5.84 s, and their mean height is the 7 m flume's
//   within 0.2 %. The last 0.6 s of the window hold no whole wave.
// At dx = 0.02 m (d / dx = 12.5, H / dx = 1.5) the run is about 3,400
// particles over 30,500 steps.

let depth = 0.25;                           // m, d
let g = 9.81;
let kd = 1.0;
let k = kd / depth;                         // 4 /m
let tanh_kd = (exp(2.0 * kd) - 1.0) / (exp(2.0 * kd) + 1.0);
let omega = sqrt(g * k * tanh_kd);          // 5.467 rad/s, eq. 9.4
let period = 2.0 * PI() / omega;            // 1.149 s
let sinh_2kd = 0.5 * (exp(2.0 * kd) - exp(-2.0 * kd));
let cosh_2kd = 0.5 * (exp(2.0 * kd) + exp(-2.0 * kd));
let cg = 0.5 * (omega / k) * (1.0 + 2.0 * kd / sinh_2kd);   // 1.060 m/s
let biesel = 2.0 * (cosh_2kd - 1.0) / (sinh_2kd + 2.0 * kd); // H / S = 0.9818, eq. 9.5

let stroke = param("stroke", 0.03);         // m, S: the paddle's full excursion
let height = biesel * stroke;               // m, H = 0.02945 m at the default stroke
let length = 4.0;                           // m, l: paddle face to the far wall
let probe_x = 2.0 * depth;                  // m from the paddle's mean face
let from = period + probe_x / cg;           // 1.62 s
let to = (2.0 * length - probe_x) / cg - 0.5 * period;   // 6.50 s

let dx = param("dx", 0.02);                 // m (d / dx = 12.5)
let t_end = param("t_end", to + 0.05);

spacing(dx);
kernel(param("kernel", "gaussian"), param("h_over_dx", 1.2));
density(1000.0);
viscosity(param("mu", 1.0e-3));
gravity(0.0, -g);
// Ten times the free-fall speed through the depth (the flow itself is
// far slower, omega S / 2 = 0.08 m/s at the paddle).
sound_speed(param("c", 10.0 * sqrt(2.0 * g * depth)));
eos("linear");
density_diffusion(param("density_diffusion", "fourtakas"), param("delta", 0.1));

// The boundary model of the walls and the paddle (docs/method.md §3, §8):
// "dbc", "adami" or "mdbc".
boundary(param("boundary", "adami"));

// The paddle: a solid rectangle three particles thick from the floor to
// the top of the tank, its face at x = 0; dry behind, with room for half
// the stroke and more before the back wall.
let paddle = 3.0 * dx;
let freeboard = 0.15;                       // m of tank above the still surface
tank(-paddle - stroke, -depth, length, freeboard);
// The paddle's path, x(t) = (S/2) r(t) sin(omega t) with the ramp
// r(t) = (1 - cos(pi t / T))/2 = sin^2(pi t / 2T) over the first period
// (written without literal numbers, so that a bad one is refused at its
// own line rather than at the body's).
let ramp = period;
let half_stroke = 0.5 * stroke;
let ramp_rate = 0.5 * PI() / ramp;
let paddle_x = |t| if t < ramp { half_stroke * sin(ramp_rate * t) * sin(ramp_rate * t) * sin(omega * t) } else { half_stroke * sin(omega * t) };
body(#{
    shape: "rectangle",
    width: paddle,
    height: depth + freeboard,
    x: -0.5 * paddle,
    y: 0.5 * (freeboard - depth),
    density: 1000.0,
    motion: #{ angle: 0.0, x: paddle_x },
});
fluid_block(0.0, -depth, length, 0.0);

run_until(t_end);
output_every(param("output_every", 0.02));  // 57 samples a period
vtk_every(param("vtk_every", 0.5));
cfl(param("cfl", 0.2));

// The surface at the probe: the depth of water there, read with a kernel
// of 2 dx (probe::surface_elevation).
surface_elevation("eta_probe", probe_x);

// The mean zero-up-crossing height in the window against Biesel's.
compare_wave_height(#{ column: "eta_probe", from: from, to: to, theory_m: height,
                       reference: "Biesel" });
