// Contact without water: a box (0.2 m x 0.1 m, 500 kg/m^3) released at
// rest 0.1 m above the floor of an empty tank, tilted by 0.2 rad, falls,
// lands on a corner, rocks onto its long face and comes to rest there
// (docs/method.md §4, eqs. 4.3-4.6).
// Healthy: at the end its centre stands half its height plus the contact
// film (dx/2) above the floor, within dx/10; it lies flat (angle within
// 0.01 rad), at rest (speed under 1 cm/s, rotation under 0.05 rad/s), no
// energy gained, nothing through a wall. No friction: its centre falls
// straight down.

let dx = param("dx", 0.01);
let h = 0.1;
let rest = 0.5 * h + 0.5 * dx;

spacing(dx);
density(1000.0);
viscosity(1.0e-3);
gravity(0.0, -9.81);
sound_speed(25.0);
tank(0.6, 0.4);
body(#{ shape: "rectangle", width: 0.2, height: h, x: 0.3, y: 0.2, angle: 0.2, density: 500.0 });
run_until(param("t_end", 2.0));
output_every(0.01);

max_energy_drift(0.01);
max_wall_penetration(0.5 * dx);
expect_final("body_y", rest - 0.1 * dx, rest + 0.1 * dx);
expect_final("body_angle", -0.01, 0.01);
expect_final("body_vy", -0.01, 0.01);
expect_final("body_omega", -0.05, 0.05);
expect_final("body_x", 0.3 - 0.1 * dx, 0.3 + 0.1 * dx);
expect("ok");
