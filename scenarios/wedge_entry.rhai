// Free-fall water entry of a wedge: the drop test of Yettou, Desrochers &
// Champoux (2006), as set up by Sun et al. (2015). A wedge of breadth
// 1.2 m and deadrise 25 degrees, 94 kg per metre of span, enters calm
// water 1.1 m deep in a 2.5 m wide tank at 5.05 m/s; guided in the
// experiment, it moves vertically and does not turn. Its downward
// velocity against time from first contact is compared with the
// experiment's (digitised from Sun et al. 2015's plot).
// Origin at the keel at first contact, on the undisturbed surface; y up.

let breadth = 1.2;                          // m
let deadrise = 25.0 * PI() / 180.0;
let chine = 0.5 * breadth * tan(deadrise);  // m, height of the chines above the keel
let v0 = 5.05;                              // m/s at first contact
let g = 9.81;

let dx = param("dx", 0.01);                 // m, initial spacing (breadth/dx = 120)
let t_end = param("t_end", 0.04);           // s after first contact (the data end at 40 ms)

spacing(dx);
kernel(param("kernel", "gaussian"), param("h_over_dx", 1.2));
density(1000.0);
viscosity(param("mu", 1.0e-3));
gravity(0.0, -g);
// 16 times the entry speed: at 60 m/s the thin jets off the chines compress
// by over 10 % near 40 ms at dx = 0.01 (measured); at 80 m/s they stay below.
sound_speed(param("c", 80.0));
eos("linear");
let diffusion = param("density_diffusion", "fourtakas");   // "none", "molteni" or "fourtakas"
if diffusion != "none" { density_diffusion(diffusion, param("delta", 0.1)); }
max_density_deviation(param("max_density_deviation", 0.1));

// The boundary model of the walls and the wedge (docs/method.md §3, §8):
// "dbc", "adami" or "mdbc" (mdbc needs the density diffusion).
boundary(param("boundary", "adami"));
tank(-1.25, -1.1, 1.25, 0.6);
fluid_block(-1.25, -1.1, 1.25, 0.0);

body(#{
    shape: "polygon",
    vertices: [[0.0, 0.0], [0.5 * breadth, chine], [-0.5 * breadth, chine]],
    mass: 94.0,
    vy: -v0,
    rotation: "fixed",
});

run_until(t_end);
output_every(param("output_every", 0.0005));
vtk_every(param("vtk_every", 0.01));
cfl(param("cfl", 0.2));
snapshots([0.01, 0.02, 0.03]);

// The experiment's velocity is downward positive: body_vy = -V.
compare(#{
    quantity: "body_vy",
    file: "../reference_data/wedge_freefall_yettou2006_exp_velocity_via_Sun2015.csv",
    t_column: "t_ms", t_scale: 0.001,
    value_column: "V_m_per_s", value_scale: -1.0,
    unit: "m/s", axes: "si", style: "markers",
});
