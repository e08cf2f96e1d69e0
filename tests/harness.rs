//! The harness jobs through the real binary: `sweep` (one row per run,
//! the report, the chart, the convergence table), `stability` (a verdict
//! per case, the exit status) and `plot DIR` on their folders; and their
//! bad input (exit status 2, the line named); `sweep --replicas`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn splashdown(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_splashdown"))
        .args(args)
        .output()
        .expect("start splashdown")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn dam_break() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/dam_break.rhai")
}

/// A CSV file's header and rows as text cells.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let header = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|rec| rec.unwrap().iter().map(String::from).collect())
        .collect();
    (header, rows)
}

fn cell<'a>(header: &[String], row: &'a [String], name: &str) -> &'a str {
    let i = header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"));
    &row[i]
}

fn is_png(path: &Path) -> bool {
    std::fs::read(path).is_ok_and(|b| b.starts_with(b"\x89PNG\r\n\x1a\n"))
}

#[test]
fn sweep_writes_one_row_per_run_with_the_errors_each_run_reported() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("sweep");
    // Two sound speeds at two spacings of the dam break, 0.05 s each.
    let a = 0.05715;
    let dxs = format!("dx={},{}", a / 8.0, a / 12.0);
    let o = splashdown(&[
        "sweep",
        dam_break().to_str().unwrap(),
        "--vary",
        &dxs,
        "--vary",
        "c=25,35",
        "--set",
        "t_end=0.05",
        "--threads",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = read_csv(&out.join("sweep.csv"));
    for c in [
        "dx",
        "c",
        "status",
        "steps",
        "wall_seconds",
        "particles_total",
        "particle_steps_per_second",
        "err_dambreak_martin_moyce_1952_table2_surge_n2_2_rms",
        "err_dambreak_martin_moyce_1952_table2_surge_n2_2_max_abs",
    ] {
        assert!(header.iter().any(|h| h == c), "no column {c} in {header:?}");
    }
    assert_eq!(rows.len(), 4, "2 sound speeds x 2 spacings");
    for row in &rows {
        assert_eq!(cell(&header, row, "status"), "ok");
        // The row agrees with the run's own summary.
        let run = out.join(cell(&header, row, "run"));
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).unwrap())
                .unwrap();
        assert_eq!(
            cell(&header, row, "steps").parse::<u64>().unwrap(),
            summary["steps"].as_u64().unwrap()
        );
        let p = &summary["particles"];
        let total = p["fluid"].as_u64().unwrap() + p["wall"].as_u64().unwrap();
        assert_eq!(
            cell(&header, row, "particles_total")
                .parse::<u64>()
                .unwrap(),
            total
        );
        assert_eq!(
            summary["params"]["c"].as_f64().unwrap(),
            cell(&header, row, "c").parse::<f64>().unwrap()
        );
        let rms: f64 = cell(
            &header,
            row,
            "err_dambreak_martin_moyce_1952_table2_surge_n2_2_rms",
        )
        .parse()
        .unwrap();
        let reported = summary["errors"]
            .as_array()
            .unwrap()
            .iter()
            .find(|e| e["metric"] == "rms")
            .unwrap()["value"]
            .as_f64()
            .unwrap();
        assert!(
            (rms - reported).abs() <= 1e-12 * reported,
            "{rms} vs {reported}"
        );
        // The run's point-by-point table holds the points the error was
        // taken over: its differences give the same rms.
        let (h, points) = read_csv(&run.join("compare_front.csv"));
        let number = |p: &[String], c: &str| cell(&h, p, c).parse::<f64>().unwrap();
        let error = &summary["errors"][0];
        assert_eq!(points.len() as u64, error["points"].as_u64().unwrap());
        let mut sum2 = 0.0;
        for p in &points {
            assert_eq!(
                cell(&h, p, "reference"),
                error["reference"].as_str().unwrap()
            );
            let d = number(p, "run_value") - number(p, "reference_value");
            assert!((d - number(p, "difference")).abs() <= 1e-12 * a, "{p:?}");
            sum2 += d * d;
        }
        let table_rms = (sum2 / points.len() as f64).sqrt();
        assert!(
            (table_rms - reported).abs() <= 1e-9 * reported,
            "{table_rms} vs {reported}"
        );
        // sweep.md shows the same differences, in mm, in the run's row.
        let shown: String = (points.iter())
            .map(|p| format!(" {:+.2} |", 1e3 * number(p, "difference")))
            .collect();
        let variant = cell(&header, row, "variant");
        let md = std::fs::read_to_string(out.join("sweep.md")).unwrap();
        assert!(
            md.lines()
                .any(|l| l.starts_with(&format!("| {variant} |")) && l.ends_with(&shown)),
            "no row of {variant} ending {shown} in\n{md}"
        );
        assert!(cell(&header, row, "wall_seconds").parse::<f64>().unwrap() > 0.0);
    }
    assert!(is_png(&out.join("error_vs_runtime.png")));
    let md = std::fs::read_to_string(out.join("sweep.md")).unwrap();
    assert!(md.contains("## Convergence with dx"), "{md}");
    assert!(md.contains("| c=25 |") && md.contains("| c=35 |"), "{md}");

    // `plot DIR` redraws the chart from sweep.csv.
    std::fs::remove_file(out.join("error_vs_runtime.png")).unwrap();
    let o = splashdown(&["plot", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(is_png(&out.join("error_vs_runtime.png")));
}

/// Still water in a small tank, with a sweep or cases added by the test.
const STILL: &str = r#"
let dx = param("dx", 0.02);
let c = param("c", 20.0);
spacing(dx);
gravity(0.0, -9.81);
sound_speed(c);
tank(0.4, 0.3);
fluid_block(0.0, 0.0, 0.4, 0.2);
run_until(param("t_end", 0.02));
"#;

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn sweep_declared_in_the_script_runs_every_variant_at_every_spacing() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = write(
        tmp.path(),
        "still.rhai",
        &format!(
            "{STILL}sweep(#{{ dx: [0.04, 0.02], variants: [#{{ label: \"slow sound\", c: 15.0 }}, #{{ label: \"fast sound\", c: 30.0 }}] }});\n"
        ),
    );
    let out = tmp.path().join("out");
    let o = splashdown(&[
        "sweep",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = read_csv(&out.join("sweep.csv"));
    let got: Vec<(String, String, String)> = rows
        .iter()
        .map(|r| {
            (
                cell(&header, r, "variant").to_string(),
                cell(&header, r, "c").to_string(),
                cell(&header, r, "dx").to_string(),
            )
        })
        .collect();
    let want = [
        ("slow sound", "15", "0.04"),
        ("slow sound", "15", "0.02"),
        ("fast sound", "30", "0.04"),
        ("fast sound", "30", "0.02"),
    ];
    assert_eq!(got.len(), want.len());
    for ((v, c, dx), (wv, wc, wdx)) in got.iter().zip(want) {
        assert_eq!((v.as_str(), c.as_str(), dx.as_str()), (wv, wc, wdx));
    }
    // Halving dx quadruples the particles of the block (100 -> 400 fluid).
    let fluid = |row: &Vec<String>| {
        let run = out.join(cell(&header, row, "run"));
        let s: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).unwrap())
                .unwrap();
        s["particles"]["fluid"].as_u64().unwrap()
    };
    assert_eq!((fluid(&rows[0]), fluid(&rows[1])), (50, 200));
}

#[test]
fn sweep_of_an_undeclared_parameter_names_the_sweep_line() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = write(
        tmp.path(),
        "bad.rhai",
        &format!("{STILL}sweep(#{{ dx: [0.04], variants: [#{{ cc: 15.0 }}] }});\n"),
    );
    let o = splashdown(&["sweep", scene.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    let line = STILL.lines().count() + 1;
    assert!(e.contains(&format!("bad.rhai:{line}")), "{e}");
    assert!(e.contains("`cc`") && e.contains("did you mean `c`"), "{e}");
}

#[test]
fn sweep_without_vary_or_declaration_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = write(tmp.path(), "plain.rhai", STILL);
    let o = splashdown(&["sweep", scene.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--vary"), "{}", stderr(&o));
    let o = splashdown(&["sweep", scene.to_str().unwrap(), "--vary", "dx"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("NAME=V1,V2"), "{}", stderr(&o));
}

#[test]
fn stability_gives_each_case_its_verdict_and_fails_on_a_wrong_one() {
    let tmp = tempfile::tempdir().unwrap();
    // Healthy, as expected.
    let calm = write(
        tmp.path(),
        "a_calm.rhai",
        &format!("{STILL}expect(\"ok\");\n"),
    );
    // c = 2 m/s: the column is compressed by 0.2 g / c^2 = 49 % at rest,
    // far beyond the 3 % asked: unstable at the start, as expected.
    let soft = write(
        tmp.path(),
        "b_soft.rhai",
        &format!(
            "{STILL}max_density_deviation(0.03);\nexpect(\"unstable\", \"density deviation\");\n"
        )
        .replace("param(\"c\", 20.0)", "param(\"c\", 2.0)"),
    );
    // The same still water, but its script expects it to blow up: wrong.
    let wrong = write(
        tmp.path(),
        "c_wrong.rhai",
        &format!("{STILL}expect(\"unstable\");\n"),
    );
    let out = tmp.path().join("stab");
    let o = splashdown(&[
        "stability",
        calm.to_str().unwrap(),
        soft.to_str().unwrap(),
        wrong.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(stderr(&o).contains("not: c_wrong"), "{}", stderr(&o));
    let (header, rows) = read_csv(&out.join("stability.csv"));
    for c in [
        "case",
        "status",
        "reason",
        "steps",
        "wall_seconds",
        "max_density_deviation",
        "energy_drift",
        "min_dt",
        "as_expected",
    ] {
        assert!(header.iter().any(|h| h == c), "no column {c}");
    }
    let verdict = |i: usize| {
        (
            cell(&header, &rows[i], "case"),
            cell(&header, &rows[i], "status"),
            cell(&header, &rows[i], "as_expected"),
        )
    };
    assert_eq!(verdict(0), ("a_calm", "ok", "true"));
    assert_eq!(verdict(1), ("b_soft", "unstable", "true"));
    assert!(cell(&header, &rows[1], "reason").contains("density deviation"));
    assert_eq!(verdict(2), ("c_wrong", "ok", "false"));
    // Still water neither gains nor loses much energy in 0.02 s.
    let drift: f64 = cell(&header, &rows[0], "energy_drift").parse().unwrap();
    assert!(drift.abs() < 1e-3, "energy drift {drift}");
    let md = std::fs::read_to_string(out.join("stability.md")).unwrap();
    assert!(md.contains("2 of 3 cases"), "{md}");
    assert!(is_png(&out.join("energy_drift.png")));
    std::fs::remove_file(out.join("energy_drift.png")).unwrap();
    let o = splashdown(&["plot", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(is_png(&out.join("energy_drift.png")));

    // Three cases two at a time: the same verdicts, all but wall times.
    let parallel = tmp.path().join("stab2");
    let o = splashdown(&[
        "stability",
        calm.to_str().unwrap(),
        soft.to_str().unwrap(),
        wrong.to_str().unwrap(),
        "--jobs",
        "2",
        "--out",
        parallel.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert_eq!(
        without_wall_times(&parallel.join("stability.csv")),
        without_wall_times(&out.join("stability.csv"))
    );
}

#[test]
fn stability_variants_are_cases_with_their_own_verdicts_and_bounds() {
    let tmp = tempfile::tempdir().unwrap();
    let script = write(
        tmp.path(),
        "still.rhai",
        &format!(
            "{STILL}max_density_deviation(0.05);\n\
             expect_final(\"kinetic_energy\", 0.0, 1.0);\n\
             variant(#{{ name: \"stiff\", set: #{{ c: 40.0 }} }});\n\
             variant(#{{ name: \"soft\", set: #{{ c: 3.0 }}, expect: \"unstable\", reason: \"density\" }});\n"
        ),
    );
    let out = tmp.path().join("stab");
    let o = splashdown(&[
        "stability",
        script.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = read_csv(&out.join("stability.csv"));
    assert_eq!(rows.len(), 2);
    assert_eq!(cell(&header, &rows[0], "case"), "still-stiff");
    assert_eq!(cell(&header, &rows[1], "case"), "still-soft");
    assert_eq!(cell(&header, &rows[1], "status"), "unstable");
    assert!(out.join("still-stiff/series.csv").is_file());

    // A bound the run cannot meet makes the case fail, with the figure.
    let strict = write(
        tmp.path(),
        "strict.rhai",
        &format!("{STILL}expect_final(\"t\", 5.0, 6.0);\n"),
    );
    let o = splashdown(&[
        "stability",
        strict.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let (header, rows) = read_csv(&out.join("stability.csv"));
    assert_eq!(cell(&header, &rows[0], "status"), "ok");
    assert_eq!(cell(&header, &rows[0], "as_expected"), "false");
    assert!(
        cell(&header, &rows[0], "bounds").contains("t = 2.0000e-2"),
        "{:?}",
        rows[0]
    );
}

#[test]
fn bad_stability_declarations_name_their_line() {
    let tmp = tempfile::tempdir().unwrap();
    let n = STILL.lines().count() + 1;
    for (text, words) in [
        ("expect(\"fine\");", vec!["\"ok\" or \"unstable\""]),
        ("expect(\"ok\", \"why\");", vec!["only with \"unstable\""]),
        (
            "expect_final(\"speed\", 0.0, 1.0);",
            vec!["no series column \"speed\""],
        ),
        ("variant(#{ name: \"a b\" });", vec!["letters, digits"]),
        (
            "variant(#{ name: \"x\", set: #{ cee: 1.0 } });",
            vec!["`cee`", "did you mean `c`"],
        ),
        (
            "variant(#{ name: \"x\", expext: \"ok\" });",
            vec!["did you mean `expect`"],
        ),
        ("jitter(0.7);", vec!["[0, 0.5)"]),
    ] {
        let p = write(tmp.path(), "bad.rhai", &format!("{STILL}{text}\n"));
        let o = splashdown(&["stability", p.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{text}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(e.contains(&format!("bad.rhai:{n}")), "{text}: {e}");
        for w in words {
            assert!(e.contains(w), "{text}: no `{w}` in {e}");
        }
    }
}

#[test]
fn the_stability_suite_loads_and_has_every_case_it_documents() {
    // `cargo test` runs in the package folder, where `stability` looks.
    let cases = splashdown::harness::stability::plan(&[]).unwrap_or_else(|e| panic!("{e}"));
    let names: Vec<&str> = cases.iter().map(|c| c.name.as_str()).collect();
    for want in [
        "stiff_eos",
        "too_compressible",
        "viscous",
        "steel_entry",
        "light_body",
        "hydrostatic_long",
        "jittered",
        "cfl_too_large",
        "body_at_wall",
        "entry_variants-ns",
        "entry_variants-lans_paper",
        "entry_variants-lans_difference",
        "entry_variants-ns_fourtakas",
        "entry_variants-ns_artificial_viscosity",
        "entry_variants-ns_shifting",
    ] {
        assert!(names.contains(&want), "no case {want} in {names:?}");
    }
    let by_name = |n: &str| cases.iter().find(|c| c.name == n).unwrap();
    assert!(by_name("too_compressible").expect.unstable);
    assert!(by_name("cfl_too_large").expect.unstable);
    assert!(!by_name("stiff_eos").expect.unstable);
    // Each stiff case is what its name says.
    let stiff = &by_name("stiff_eos").scene;
    assert!(stiff.fluid.c >= 100.0 * stiff.speed_scale() * (1.0 - 1e-12));
    let soft = &by_name("too_compressible").scene;
    assert!(soft.fluid.c <= 3.0 * soft.speed_scale() * (1.0 + 1e-12));
    assert!(
        !soft.warnings().is_empty(),
        "a sound speed of 3x is warned of"
    );
    assert!(by_name("viscous").scene.fluid.mu >= 1000.0 * 1.0e-3);
    assert_eq!(by_name("hydrostatic_long").scene.run.t_end, 5.0);
    assert_eq!(by_name("jittered").scene.jitter.map(|j| j.0), Some(0.2));
    let steel = &by_name("steel_entry").scene;
    assert_eq!(steel.bodies[0].velocity[1], -20.0);
}

/// The pixels of a PNG: width, height and RGB(A) rows.
fn decode_png(path: &Path) -> (usize, usize, usize, Vec<u8>) {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    (info.width as usize, info.height as usize, channels, buf)
}

/// How many groups of dark pixels (tick labels) a chart has beside each
/// axis: below the x axis past its tick marks, and left of the y axis. The
/// axes are the row and the column with the most dark pixels (the axis
/// lines); groups are runs of columns (rows) with ink, 6 px apart or more.
fn tick_label_groups(path: &Path) -> (usize, usize) {
    let (w, h, n, px) = decode_png(path);
    let dark = |x: usize, y: usize| {
        let i = (y * w + x) * n;
        px[i] < 110 && px[i + 1] < 110 && px[i + 2] < 110
    };
    let axis_row = (0..h)
        .max_by_key(|&y| (0..w).filter(|&x| dark(x, y)).count())
        .unwrap();
    let axis_col = (0..w)
        .max_by_key(|&x| (0..h).filter(|&y| dark(x, y)).count())
        .unwrap();
    let groups = |inked: Vec<bool>| {
        let (mut count, mut gap) = (0, usize::MAX);
        for ink in inked {
            if ink {
                if gap >= 6 {
                    count += 1;
                }
                gap = 0;
            } else {
                gap = gap.saturating_add(1);
            }
        }
        count
    };
    let below = (axis_row + 8)..(axis_row + 30).min(h);
    let x_labels = groups(
        (axis_col + 1..w)
            .map(|x| below.clone().any(|y| dark(x, y)))
            .collect(),
    );
    let left = axis_col.saturating_sub(70)..axis_col.saturating_sub(8);
    let y_labels = groups(
        (0..axis_row)
            .map(|y| left.clone().any(|x| dark(x, y)))
            .collect(),
    );
    (x_labels, y_labels)
}

#[test]
fn sweep_charts_number_every_axis_whether_narrow_or_wide() {
    let tmp = tempfile::tempdir().unwrap();
    // The headline case: errors of 26-31 mm over 1.7-8.5 s, less than a
    // decade either way; and a sweep spanning decades on both axes.
    let narrow = [(1.7, 0.0312), (3.9, 0.0281), (2.6, 0.0297), (8.5, 0.0263)];
    let wide = [(0.5, 0.3), (12.0, 0.02), (300.0, 1.5e-3), (2000.0, 1e-4)];
    for (name, points) in [("narrow", narrow), ("wide", wide)] {
        let dir = tmp.path().join(name);
        std::fs::create_dir_all(&dir).unwrap();
        let mut csv = String::from(
            "run,variant,model,dx,model_label,status,steps,wall_seconds,particles_total,particle_steps_per_second,err_ref_rms,reason\n",
        );
        for (i, (wall, err)) in points.iter().enumerate() {
            let (model, dx) = (["ns", "lans"][i / 2], [0.02, 0.015][i % 2]);
            csv += &format!(
                "{model}_dx{dx},{model},{model},{dx},{model},ok,100,{wall},1000,1e5,{err},\n"
            );
        }
        std::fs::write(dir.join("sweep.csv"), csv).unwrap();
        let o = splashdown(&["plot", dir.to_str().unwrap()]);
        assert!(o.status.success(), "{}", stderr(&o));
        let chart = dir.join("error_vs_runtime.png");
        assert!(is_png(&chart));
        let (x, y) = tick_label_groups(&chart);
        assert!(x >= 3, "{name}: {x} tick labels under the x axis");
        assert!(y >= 3, "{name}: {y} tick labels left of the y axis");
    }
}

/// A sweep table without its wall-time columns, which alone may differ
/// between two sweeps of one plan (serial or parallel, sharded or not).
fn without_wall_times(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    const WALL: [&str; 2] = ["wall_seconds", "particle_steps_per_second"];
    let (header, rows) = read_csv(path);
    let keep: Vec<usize> = (0..header.len())
        .filter(|&i| !WALL.contains(&header[i].as_str()))
        .collect();
    let pick = |r: &[String]| keep.iter().map(|&i| r[i].clone()).collect::<Vec<_>>();
    (pick(&header), rows.iter().map(|r| pick(r)).collect())
}

#[test]
fn parallel_sweep_gives_the_serial_sweeps_results() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = write(tmp.path(), "still.rhai", STILL);
    let mut tables = Vec::new();
    for jobs in ["1", "2"] {
        let out = tmp.path().join(format!("jobs{jobs}"));
        let o = splashdown(&[
            "sweep",
            scene.to_str().unwrap(),
            "--vary",
            "dx=0.04,0.03",
            "--vary",
            "c=20,30",
            "--jobs",
            jobs,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let md = std::fs::read_to_string(out.join("sweep.md")).unwrap();
        assert!(md.contains(&format!("{jobs} at a time")), "{md}");
        tables.push(without_wall_times(&out.join("sweep.csv")));
    }
    assert_eq!(tables[0].1.len(), 4);
    assert!(tables[0].0.iter().any(|h| h == "steps"));
    assert_eq!(tables[0], tables[1]);
}

#[test]
fn thread_counts_far_above_the_cores_are_refused_and_above_them_warned() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = write(tmp.path(), "still.rhai", STILL);
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let scene = scene.to_str().unwrap();
    let out = tmp.path().join("out");
    let out = out.to_str().unwrap();
    let far = (100 * cores).to_string();
    for args in [
        vec!["run", scene, "--threads", &far, "--out", out],
        vec![
            "sweep",
            scene,
            "--vary",
            "dx=0.04",
            "--threads",
            &far,
            "--out",
            out,
        ],
        vec![
            "sweep", scene, "--vary", "dx=0.04", "--jobs", &far, "--out", out,
        ],
    ] {
        let o = splashdown(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains("hint:"), "{}", stderr(&o));
        assert!(!Path::new(out).exists(), "{args:?} ran");
    }
    // --jobs 2 x --threads <cores>: more threads than cores, said so.
    let c = cores.to_string();
    let o = splashdown(&[
        "sweep",
        scene,
        "--vary",
        "dx=0.04",
        "--jobs",
        "2",
        "--threads",
        &c,
        "--out",
        out,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let warned = format!("--jobs 2 x --threads {cores} = {} threads", 2 * cores);
    assert!(stderr(&o).contains(&warned), "{}", stderr(&o));
}

#[test]
fn an_output_folder_that_cannot_be_made_is_named_with_a_hint() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = write(tmp.path(), "still.rhai", STILL);
    let plain = write(tmp.path(), "plain", "not a folder");
    let out = plain.join("run");
    let o = splashdown(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains(&format!(
            "{}: error: cannot create the output folder",
            out.display()
        )),
        "{err}"
    );
    assert!(
        err.contains(&format!("hint: {} is a plain file", plain.display())),
        "{err}"
    );
}

#[test]
fn a_full_disk_ends_with_status_4_and_a_summary_saying_why() {
    // /dev/full fails every write with "no space left on device".
    if !Path::new("/dev/full").exists() {
        eprintln!("no /dev/full here: skipped");
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let scene = write(tmp.path(), "still.rhai", STILL);
    let out = tmp.path().join("run");
    std::fs::create_dir_all(&out).unwrap();
    std::os::unix::fs::symlink("/dev/full", out.join("series.csv")).unwrap();
    let o = splashdown(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("series.csv") && err.contains("hint: the disk is full"),
        "{err}"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "failed");
    assert!(
        summary["reason"].as_str().unwrap().contains("series.csv"),
        "{summary}"
    );
}

#[test]
fn two_shards_merged_are_the_unsharded_sweep_and_a_missing_or_doubled_shard_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = write(tmp.path(), "still.rhai", STILL);
    let sweep = |out: &Path, extra: &[&str]| {
        let vary = ["--vary", "dx=0.04,0.03", "--vary", "c=20,30,40"];
        sweep_ok(&scene, &vary, out, extra);
    };
    let whole = tmp.path().join("whole");
    sweep(&whole, &[]);
    let shards = [tmp.path().join("s1"), tmp.path().join("s2")];
    sweep(&shards[0], &["--shard", "1/2"]);
    sweep(&shards[1], &["--shard", "2/2"]);
    let (_, part) = read_csv(&shards[0].join("sweep.csv"));
    assert_eq!(part.len(), 3, "6 runs in 2 shards");
    let merged = tmp.path().join("merged");
    let dirs = |d: &[&Path]| {
        d.iter()
            .map(|p| p.to_str().unwrap().to_string())
            .collect::<Vec<_>>()
    };
    let mut args = vec!["sweep".to_string(), "merge".into()];
    args.extend(dirs(&[&shards[1], &shards[0]]));
    args.extend(["--out".into(), merged.to_str().unwrap().into()]);
    let o = splashdown(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", stderr(&o));
    let table = without_wall_times(&whole.join("sweep.csv"));
    assert_eq!(table.1.len(), 6);
    assert_eq!(without_wall_times(&merged.join("sweep.csv")), table);
    // Still water compares with no data, so it has no chart, only the report.
    assert!(merged.join("sweep.md").is_file());
    assert!(merged.join(&table.1[0][0]).join("summary.json").is_file());
    // A shard missing, or one given twice: refused, named.
    for (given, says) in [
        (vec![&shards[0]], "shard 2/2 missing"),
        (
            vec![&shards[0], &shards[0], &shards[1]],
            "shard 1/2 is given twice",
        ),
    ] {
        let mut args = vec!["sweep".to_string(), "merge".into()];
        args.extend(given.iter().map(|p| p.to_str().unwrap().to_string()));
        args.extend([
            "--out".into(),
            tmp.path().join("bad").to_str().unwrap().into(),
        ]);
        let o = splashdown(&args.iter().map(String::as_str).collect::<Vec<_>>());
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(stderr(&o).contains(says), "{}", stderr(&o));
        assert!(!tmp.path().join("bad").exists());
    }
}

#[test]
fn a_sweep_stopped_by_ctrl_c_resumes_to_the_same_table() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = write(tmp.path(), "still.rhai", STILL);
    // A quick run, then a slow one to stop midway (about 2 s on an idle
    // core: at dx = 1 cm it took 0.3 s, and had ended before the stop).
    let args = |out: &Path| {
        vec![
            "sweep".to_string(),
            scene.to_str().unwrap().into(),
            "--vary".into(),
            "dx=0.04,0.005".into(),
            "--set".into(),
            "t_end=0.1".into(),
            "--threads".into(),
            "1".into(),
            "--out".into(),
            out.to_str().unwrap().into(),
        ]
    };
    let whole = tmp.path().join("whole");
    let o = splashdown(&args(&whole).iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", stderr(&o));

    let out = tmp.path().join("stopped");
    let child = Command::new(env!("CARGO_BIN_EXE_splashdown"))
        .args(args(&out))
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let slow = out.join("dx0.005");
    let start = std::time::Instant::now();
    // Stopped once its series has two rows: under way, far from its end.
    let rows = |p: &Path| std::fs::read_to_string(p).map_or(0, |t| t.lines().count());
    while rows(&slow.join("series.csv")) < 3 {
        assert!(
            start.elapsed().as_secs() < 60,
            "the second run never got under way"
        );
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    let (header, rows) = read_csv(&out.join("sweep.csv"));
    assert_eq!(rows.len(), 2, "{rows:?}");
    assert_eq!(cell(&header, &rows[0], "status"), "ok");
    assert_eq!(cell(&header, &rows[1], "status"), "interrupted");
    assert!(!checkpoints(&slow).is_empty());

    let mut again = args(&out);
    let at = again.iter().position(|a| a == "--out").unwrap();
    again[at] = "--resume".into();
    let o = splashdown(&again.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("dx0.04: about") && err.contains("(finished before: kept)"),
        "{err}"
    );
    assert!(err.contains("(resumed from its checkpoint)"), "{err}");
    assert_eq!(
        without_wall_times(&out.join("sweep.csv")),
        without_wall_times(&whole.join("sweep.csv"))
    );
    // The resumed run's series is the uninterrupted one's, byte for byte.
    assert_eq!(
        std::fs::read(slow.join("series.csv")).unwrap(),
        std::fs::read(whole.join("dx0.005").join("series.csv")).unwrap()
    );
}

fn checkpoints(run: &Path) -> Vec<PathBuf> {
    std::fs::read_dir(run.join("checkpoints"))
        .map(|d| d.flatten().map(|e| e.path()).collect())
        .unwrap_or_default()
}

/// Decodes standard base64 (the report's data URIs).
fn unbase64(text: &str) -> Vec<u8> {
    const ABC: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let digits: Vec<u32> = text
        .bytes()
        .filter(|&b| b != b'=')
        .map(|b| ABC.iter().position(|&a| a == b).expect("a base64 digit") as u32)
        .collect();
    let mut out = Vec::new();
    for chunk in digits.chunks(4) {
        let n = chunk
            .iter()
            .enumerate()
            .fold(0, |n, (k, d)| n | d << (18 - 6 * k));
        for k in 0..chunk.len() - 1 {
            out.push((n >> (16 - 8 * k)) as u8);
        }
    }
    out
}

/// A small sweep of the dam break (it has reference data, so charts) and
/// its report; returns the report's path and its text.
fn sweep_report(tmp: &Path) -> (PathBuf, String) {
    let out = tmp.join("sweep");
    let o = splashdown(&[
        "sweep",
        dam_break().to_str().unwrap(),
        "--vary",
        "dx=0.02,0.015",
        "--set",
        "t_end=0.05",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = splashdown(&["report", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let path = out.join("report.html");
    let html = std::fs::read_to_string(&path).unwrap();
    (path, html)
}

#[test]
fn the_report_is_one_page_with_every_plot_inlined() {
    let tmp = tempfile::tempdir().unwrap();
    let (path, html) = sweep_report(tmp.path());
    let dir = path.parent().unwrap();
    // Every PNG of the sweep and of its runs is in the page, and decodes.
    let pngs = |d: &Path| {
        std::fs::read_dir(d)
            .unwrap()
            .flatten()
            .filter(|e| e.path().extension().is_some_and(|x| x == "png"))
            .count()
    };
    let expected = pngs(dir) + pngs(&dir.join("dx0.02")) + pngs(&dir.join("dx0.015"));
    let images: Vec<&str> = html.split("<img ").skip(1).collect();
    assert_eq!(images.len(), expected);
    assert!(expected >= 5, "{expected} plots");
    for img in images {
        let data = img
            .split("src=\"data:image/png;base64,")
            .nth(1)
            .expect("an inlined PNG")
            .split('"')
            .next()
            .unwrap();
        assert!(unbase64(data).starts_with(b"\x89PNG\r\n\x1a\n"));
    }
    // Nothing to fetch: no link out of the page.
    for outside in ["http://", "https://", "file://", "src=\"/", "href="] {
        assert!(!html.contains(outside), "the report refers to {outside}");
    }
    for part in [
        "Convergence with dx",
        "instruction set",
        "scene fingerprint",
        "Parameters",
    ] {
        assert!(html.contains(part), "no {part} in the report");
    }
}

/// Opt-in (`cargo test --release --test harness -- --ignored`, with
/// `chromium` on PATH; `.ci/run` installs it when SPLASHDOWN_BROWSER_TESTS=1):
/// the report loaded in headless Chromium shows every image.
#[test]
#[ignore = "needs chromium; run with --ignored"]
fn the_report_opens_in_a_browser_with_every_image_loaded() {
    let tmp = tempfile::tempdir().unwrap();
    let (path, html) = sweep_report(tmp.path());
    let images = html.matches("<img ").count();
    let o = Command::new("chromium")
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--dump-dom",
            &format!("file://{}", path.display()),
        ])
        .output()
        .expect("chromium on PATH");
    let dom = String::from_utf8_lossy(&o.stdout);
    assert!(
        dom.contains(&format!("data-images=\"{images}/{images}\"")),
        "{}",
        &dom[..dom.len().min(500)]
    );
}

/// A run that stops keeps, in `sweep.csv`, its error over a reference it
/// met at every point (the reference ends before the stop), and not over
/// one that goes on past the stop; `sweep.md` marks the kept error. The
/// case: a block of water falling freely, no tank, out of a domain whose
/// floor lies 6 cm under it (out after about 0.11 s), compared in kinetic
/// energy with 1/2 M (g t)^2 up to 0.05 s and up to 0.2 s.
#[test]
fn a_stopped_run_keeps_its_error_over_a_reference_it_completed() {
    let tmp = tempfile::tempdir().unwrap();
    let mass = 1000.0 * 0.4 * 0.2; // kg per metre of span (the curve's own scale)
    let write_reference = |name: &str, t_last: f64| {
        let mut text = String::from("# free fall of the block: 1/2 M (g t)^2\nt,ke\n");
        let n = 5;
        for i in 1..=n {
            let t = t_last * i as f64 / n as f64;
            text += &format!("{t},{}\n", 0.5 * mass * (9.81 * t) * (9.81 * t));
        }
        write(tmp.path(), name, &text);
    };
    write_reference("short.csv", 0.05);
    write_reference("long.csv", 0.2);
    let scene = write(
        tmp.path(),
        "fall.rhai",
        r#"
spacing(param("dx", 0.02));
gravity(0.0, -9.81);
sound_speed(20.0);
fluid_block(0.0, 0.0, 0.4, 0.2);
domain(-1.0, -0.05, 1.4, 1.0);
run_until(0.3);
output_every(0.005);
compare(#{ quantity: "kinetic_energy", file: "short.csv", t_column: "t", value_column: "ke", unit: "J" });
compare(#{ quantity: "kinetic_energy", file: "long.csv", t_column: "t", value_column: "ke", unit: "J" });
"#,
    );
    let out = tmp.path().join("out");
    let o = sweep_with(&scene, &["--vary", "dx=0.02"], &out, &[]);
    let (header, rows) = read_csv(&out.join("sweep.csv"));
    assert_eq!(rows.len(), 1, "{}", stderr(&o));
    let row = &rows[0];
    assert_eq!(cell(&header, row, "status"), "unstable", "{}", stderr(&o));
    assert!(cell(&header, row, "reason").contains("left the domain"));
    // The kept error is the run's own, over all five points.
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join(cell(&header, row, "run")).join("summary.json")).unwrap(),
    )
    .unwrap();
    let rms_entry = |reference: &str| {
        (summary["errors"].as_array().unwrap().iter())
            .find(|e| e["reference"] == reference && e["metric"] == "rms")
            .unwrap()
            .clone()
    };
    let (own, long) = (rms_entry("short"), rms_entry("long"));
    assert_eq!(own["points"], 5);
    assert_eq!(own["complete"], true, "{own}");
    assert_eq!(long["complete"], false, "{long}");
    let short: f64 = cell(&header, row, "err_short_rms").parse().unwrap();
    let want = own["value"].as_f64().unwrap();
    assert!((short - want).abs() <= 1e-6 * want, "{short} vs {want}");
    assert_eq!(cell(&header, row, "err_long_rms"), "");
    let md = std::fs::read_to_string(out.join("sweep.md")).unwrap();
    assert!(md.contains(" * |"), "{md}");
}

// `sweep --replicas N`: replica 1 is the run as the scene gives it, bit
// for bit; the others start jittered, so their results differ; sweep.md
// gives each error's mean, standard deviation and range over them; bad
// values of the options are refused.

/// Runs `sweep SCENE ARGS... --out OUT EXTRA...`.
fn sweep_with(scene: &Path, args: &[&str], out: &Path, extra: &[&str]) -> Output {
    let mut all = vec!["sweep", scene.to_str().unwrap()];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--out", out.to_str().unwrap()]);
    all.extend_from_slice(extra);
    splashdown(&all)
}

/// `sweep_with`, asserting that the sweep succeeded.
fn sweep_ok(scene: &Path, args: &[&str], out: &Path, extra: &[&str]) {
    let o = sweep_with(scene, args, out, extra);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// The dam break at dx = a/8 to 0.1 s, swept into `out` with `extra`.
fn replicas_sweep(out: &Path, extra: &[&str]) {
    let dx = format!("dx={}", 0.05715 / 8.0);
    let args = ["--vary", &dx, "--set", "t_end=0.1", "--threads", "2"];
    sweep_ok(&dam_break(), &args, out, extra);
}

#[test]
fn replicas_repeat_each_run_from_jittered_starts_and_report_their_spread() {
    let tmp = tempfile::tempdir().unwrap();
    let (one, three) = (tmp.path().join("one"), tmp.path().join("three"));
    replicas_sweep(&one, &[]);
    replicas_sweep(&three, &["--replicas", "3"]);

    let (header, rows) = read_csv(&three.join("sweep.csv"));
    assert_eq!(rows.len(), 3);
    let runs: Vec<&str> = rows.iter().map(|r| cell(&header, r, "run")).collect();
    let replica: Vec<&str> = rows.iter().map(|r| cell(&header, r, "replica")).collect();
    assert_eq!(replica, ["1", "2", "3"]);
    assert_eq!(runs[1], format!("{}_r2", runs[0]));
    assert_eq!(runs[2], format!("{}_r3", runs[0]));
    for r in &rows {
        assert_eq!(cell(&header, r, "status"), "ok");
    }

    // Replica 1 is the run a sweep without replicas makes, bit for bit;
    // the jittered ones differ from it and from each other.
    let series = |dir: &Path, run: &str| std::fs::read(dir.join(run).join("series.csv")).unwrap();
    let (h1, rows1) = read_csv(&one.join("sweep.csv"));
    assert_eq!(rows1.len(), 1);
    assert_eq!(cell(&h1, &rows1[0], "replica"), "1");
    let plain = series(&one, cell(&h1, &rows1[0], "run"));
    assert_eq!(series(&three, runs[0]), plain);
    assert_ne!(series(&three, runs[1]), plain);
    assert_ne!(series(&three, runs[2]), plain);
    assert_ne!(series(&three, runs[1]), series(&three, runs[2]));

    // sweep.md: every error's mean ± sample standard deviation [min, max]
    // over the three, in mm, as computed here from sweep.csv.
    let md = std::fs::read_to_string(three.join("sweep.md")).unwrap();
    let section = md
        .split("## Replicas")
        .nth(1)
        .expect("a replicas section")
        .split("## ")
        .next()
        .unwrap();
    let line = section
        .lines()
        .find(|l| l.contains("3 of 3"))
        .unwrap_or_else(|| panic!("no row of three healthy replicas in\n{section}"));
    let errors: Vec<&String> = header.iter().filter(|h| h.starts_with("err_")).collect();
    assert!(!errors.is_empty());
    let cells: Vec<&str> = line.split('|').map(str::trim).collect();
    for (k, column) in errors.iter().enumerate() {
        let v: Vec<f64> = rows
            .iter()
            .map(|r| cell(&header, r, column).parse::<f64>().unwrap() * 1e3)
            .collect();
        let mean = v.iter().sum::<f64>() / 3.0;
        let sd = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 2.0).sqrt();
        let (lo, hi) = (
            v.iter().copied().fold(f64::INFINITY, f64::min),
            v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        );
        let want = format!("{mean:.2} ± {sd:.2} [{lo:.2}, {hi:.2}]");
        // Cells: "", variant, dx, healthy, mean wall, then the errors.
        assert_eq!(cells[5 + k], want, "{column} in {line}");
    }
}

#[test]
fn bad_replica_options_are_refused_with_what_to_give() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let scene = dam_break();
    for (args, says) in [
        (&["--replicas", "0"][..], "--replicas 0"),
        (
            &["--replicas", "2", "--replica-jitter", "0"],
            "--replica-jitter 0",
        ),
        (
            &["--replicas", "2", "--replica-jitter", "0.5"],
            "--replica-jitter 0.5",
        ),
        (&["--replica-jitter", "0.001"], "without --replicas N"),
    ] {
        let o = sweep_with(&scene, &["--vary", "dx=0.02"], &out, args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "{args:?}: {}", stderr(&o));
        assert!(!out.join("sweep.csv").exists());
    }
}
