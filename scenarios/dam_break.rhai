// Dam break of Martin & Moyce (1952): a water column `a` wide and 2a high,
// held against the back wall (x = 0) of a long tank, is released at t = 0.
// The surge front is compared with their Table 2 (n^2 = 2), on that file's
// axes: T = t sqrt(2 g / a), Z = front / a.

let a = param("column_width", 0.05715);     // m (2.25 in, the experiment's larger column)
let dx = param("dx", a / 40.0);             // m, initial particle spacing
let t_end = param("t_end", 0.2);            // s; T = 3.7: the front is past 4a, not yet at the far wall
let g = 9.81;

spacing(dx);
kernel(param("kernel", "gaussian"), param("h_over_dx", 1.2));

density(1000.0);
viscosity(param("mu", 1.0e-3));
gravity(0.0, -g);
// The front runs at up to 2 sqrt(g 2a) = 2.1 m/s: c = 25 m/s keeps the
// density within about 1 % (method.md eq. 8).
sound_speed(param("c", 25.0));
eos(param("eos", "linear"));

// The boundary model of the walls and bodies (docs/method.md §3, §8):
// "dbc" (the seed's dynamic boundary particles), "adami" or "mdbc".
boundary(param("boundary", "adami"));
tank(6.0 * a, 2.5 * a);                     // open top; the front has 6a to run
fluid_block(0.0, 0.0, a, 2.0 * a);          // hydrostatic below its top

run_until(t_end);
output_every(param("output_every", 0.0025));
vtk_every(param("vtk_every", 0.02));         // ParaView frames (frames.pvd), s
cfl(param("cfl", 0.2));
snapshots([0.0, 0.1, 0.2]);

probe("front");
probe("column_height");

compare(#{
    quantity: "front",
    file: "../reference_data/dambreak_martin_moyce_1952_table2_surge_n2_2.csv",
    t_column: "T_n_t_sqrt_g_over_a",
    t_label: "time T = t √(2g/a) (-)",
    t_scale: sqrt(a / (2.0 * g)),           // t = T sqrt(a / 2g)
    value_column: "Z_over_a",
    value_label: "surge front Z = z / a (-)",
    value_scale: a,                         // front = Z a
    unit: "m",
});
