// Every model variant on the half-buoyant water entry (the seed's case,
// scenarios/water_entry_half_buoyant.rhai) at D/dx = 11, through the
// first 0.1 s after entry, when the splash jets are thinnest and fastest.
// Each variant line names the parameters it sets and the verdict it expects.
// Healthy: density within 10 % (the default limit), no energy gained
// beyond 1 %, no particle through a wall.

let r = 0.055;                              // m, cylinder radius
let g = 9.81;
let v0 = sqrt(2.0 * g * (0.5 - r));         // m/s at first contact
let dx = param("dx", 0.01);

let model_name = param("model", "ns");
let lans_form = param("lans_form", "paper");
let advect = param("advect", "u");
let shepard = param("shepard", false);
let diffusion = param("density_diffusion", "none");
let alpha = param("alpha", 0.0);
let xsph_eps = param("xsph", 0.0);
let shift = param("shifting", 0.0);

spacing(dx);
density(1000.0);
viscosity(1.0e-3);
gravity(0.0, -g);
sound_speed(40.0);
if model_name == "lans" {
    model("lans", #{ form: lans_form, advect: advect, shepard: shepard });
} else {
    model(model_name);
}
if diffusion != "none" { density_diffusion(diffusion, 0.1); }
if alpha > 0.0 { artificial_viscosity(alpha); }
if xsph_eps > 0.0 { xsph(xsph_eps); }
if shift > 0.0 { shifting(shift); }

tank(-1.0, -0.5, 1.0, 0.3);
fluid_block(-1.0, -0.5, 1.0, 0.0);
body(#{ shape: "circle", radius: r, x: 0.0, y: r, density: 500.0, vy: -v0 });
time_origin(v0 / g);
run_until(param("t_end", 0.40));
output_every(0.0025);
probe("penetration_depth");

max_energy_drift(0.01);
max_wall_penetration(0.5 * dx);

variant(#{ name: "ns" });
variant(#{ name: "lans_paper", set: #{ model: "lans" } });
variant(#{ name: "lans_paper_ubar", set: #{ model: "lans", advect: "ubar" } });
variant(#{ name: "lans_difference", set: #{ model: "lans", lans_form: "difference" } });
variant(#{ name: "lans_difference_shepard", set: #{ model: "lans", lans_form: "difference", shepard: true } });
variant(#{ name: "ns_fourtakas", set: #{ density_diffusion: "fourtakas" } });
variant(#{ name: "ns_molteni", set: #{ density_diffusion: "molteni" } });
variant(#{ name: "ns_artificial_viscosity", set: #{ alpha: 0.01 } });
variant(#{ name: "ns_xsph", set: #{ xsph: 0.5 } });
variant(#{ name: "ns_shifting", set: #{ shifting: 2.0 } });
// The seed's LANS term as written pushes free-surface particles outward
// (it is of order |u|^2 / h where the kernel support is cut); at D/dx = 22
// the splash sheet's density deviation passes 10 % about 30 ms after entry
// (issue 4). It must be reported, not run on.
variant(#{
    name: "lans_paper_fine",
    set: #{ model: "lans", dx: 0.005, t_end: 0.36 },
    expect: "unstable",
    reason: "density deviation",
});
