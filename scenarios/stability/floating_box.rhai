// A floating box at its Archimedes draft: a box of half the water's
// density, 0.2 m wide and 0.1 m high, released at rest with its centre on
// the calm surface of water 0.25 m deep (draft = half its height,
// docs/method.md §9), free to heave and roll.
// Healthy, with every boundary model: it stays there for 2 s: the centre's
// height at the end within dx/4 of the draft position, its speed under
// 1 cm/s and its rotation under 0.05 rad/s; density within 5 %, no energy
// gained, nothing through a wall. (Measured 21 December 2026, dx = 1 cm:
// within 0.2 mm of the draft with every model, rolling by at most 2e-5
// rad. Before the lattice kept its row beneath the box, src/setup.rs
// SURFACE_TIE, the DBC box heaved by 1 cm, rolled by 0.12 rad and drifted
// 5.8 cm sideways.)

let dx = param("dx", 0.01);
let model = param("boundary", "adami");

spacing(dx);
density(1000.0);
viscosity(1.0e-3);
gravity(0.0, -9.81);
sound_speed(25.0);
boundary(model);
if model == "mdbc" { density_diffusion("fourtakas", 0.1); }
tank(0.6, 0.4);
fluid_block(0.0, 0.0, 0.6, 0.25);
body(#{ shape: "rectangle", width: 0.2, height: 0.1, x: 0.3, y: 0.25, density: 500.0 });
run_until(param("t_end", 2.0));
output_every(0.01);

max_density_deviation(0.05);
max_energy_drift(0.01);
max_wall_penetration(0.5 * dx);
expect_final("body_y", 0.25 - 0.25 * dx, 0.25 + 0.25 * dx);
expect_final("body_vy", -0.01, 0.01);
expect_final("body_omega", -0.05, 0.05);

variant(#{ name: "dbc", set: #{ boundary: "dbc" } });
variant(#{ name: "adami", set: #{ boundary: "adami" } });
variant(#{ name: "mdbc", set: #{ boundary: "mdbc" } });
