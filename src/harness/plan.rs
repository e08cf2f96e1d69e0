//! The planning of a sweep: every run of it, from `--vary` lists or the
//! scene's `sweep(...)` declaration, loaded and validated before the first
//! starts, so bad input fails at once.

use super::replicas::Replicas;
use crate::error::{Error, InputError};
use crate::scene::{self, params::Overrides, Scene, Sweep, Variant};
use std::path::Path;

/// One run of a sweep, loaded and ready.
pub struct Planned {
    /// The run's folder name below the sweep's folder.
    pub name: String,
    /// The variant's label (the legend entry).
    pub variant: String,
    /// The value of every varied parameter, in column order.
    pub values: Vec<(String, String)>,
    /// Which replica of its run this is (1-based; `Replicas`).
    pub replica: u32,
    pub scene: Scene,
}

/// The sweep of `--vary NAME=V1,V2,...` lists: `dx` (when varied) is the
/// resolution axis and every other parameter makes the variants (their
/// product); without `dx` the last list is the axis.
pub fn from_vary(vary: &[(String, Vec<String>)]) -> Sweep {
    let axis = vary
        .iter()
        .position(|(n, _)| n == "dx")
        .unwrap_or(vary.len().saturating_sub(1));
    let mut variants = vec![Variant {
        label: String::new(),
        set: Overrides::new(),
    }];
    for (i, (name, values)) in vary.iter().enumerate() {
        if i == axis {
            continue;
        }
        variants = variants
            .iter()
            .flat_map(|v| {
                values.iter().map(move |value| {
                    let mut set = v.set.clone();
                    set.insert(name.clone(), value.clone());
                    let part = format!("{name}={value}");
                    let label = if v.label.is_empty() {
                        part
                    } else {
                        format!("{} {part}", v.label)
                    };
                    Variant { label, set }
                })
            })
            .collect();
    }
    Sweep {
        variants,
        axes: vary.get(axis).cloned().into_iter().collect(),
        line: 0,
    }
}

/// Parses `NAME=V1,V2,...`.
pub fn parse_vary(items: &[String]) -> Result<Vec<(String, Vec<String>)>, String> {
    let mut out: Vec<(String, Vec<String>)> = Vec::new();
    for item in items {
        let Some((name, values)) = item.split_once('=') else {
            return Err(format!("--vary {item}: expected NAME=V1,V2,..."));
        };
        let name = name.trim().to_string();
        let values: Vec<String> = values.split(',').map(|v| v.trim().to_string()).collect();
        if name.is_empty() || values.iter().any(String::is_empty) {
            return Err(format!("--vary {item}: a name or a value is empty"));
        }
        if out.iter().any(|(n, _)| *n == name) {
            return Err(format!("--vary {name} is given twice"));
        }
        out.push((name, values));
    }
    Ok(out)
}

/// A folder name: lower-case letters, digits, '-', '_' and '.' in numbers.
fn folder_name(text: &str) -> String {
    let mut s = String::new();
    for c in text.chars() {
        // A '.' is kept inside numbers only (0.005), not after words (eq.).
        let in_number = c == '.' && s.ends_with(|p: char| p.is_ascii_digit());
        if c.is_ascii_alphanumeric() || c == '-' || in_number {
            s.push(c.to_ascii_lowercase());
        } else if !s.ends_with('_') {
            s.push('_');
        }
    }
    s.trim_matches('_').to_string()
}

/// Every run of the sweep, loaded with the base `--set` values, then the
/// variant's, then the axes', each in `replicas.count` replicas (one after
/// another). With `vary` empty the scene's own `sweep(...)` declaration is
/// used.
pub fn plan(
    path: &Path,
    base: &Overrides,
    vary: &[(String, Vec<String>)],
    replicas: Replicas,
) -> Result<Vec<Planned>, Error> {
    let sweep = if vary.is_empty() {
        let scene = scene::load(path, base)?;
        scene.sweep.ok_or_else(|| {
            InputError::new(path, "the scene declares no sweep and no --vary is given").hint(
                "give --vary NAME=V1,V2,... or declare sweep(#{ dx: [...], variants: [...] }) in the script",
            )
        })?
    } else {
        from_vary(vary)
    };
    let mut columns: Vec<String> = Vec::new();
    for name in sweep
        .variants
        .iter()
        .flat_map(|v| v.set.keys())
        .chain(sweep.axes.iter().map(|(n, _)| n))
    {
        if !columns.contains(name) {
            columns.push(name.clone());
        }
    }
    // The product of the axes, the first varying slowest.
    let mut points: Vec<Vec<(String, String)>> = vec![Vec::new()];
    for (name, values) in &sweep.axes {
        points = points
            .iter()
            .flat_map(|p| {
                values.iter().map(move |v| {
                    let mut p = p.clone();
                    p.push((name.clone(), v.clone()));
                    p
                })
            })
            .collect();
    }
    let mut planned = Vec::new();
    for variant in &sweep.variants {
        for point in &points {
            let mut set = base.clone();
            set.extend(variant.set.clone());
            set.extend(point.iter().cloned());
            let scene = scene::load(path, &set).map_err(|mut e| {
                e.message = format!(
                    "{} (in the sweep's run {})",
                    e.message,
                    describe_point(&variant.label, point)
                );
                e
            })?;
            let mut name = folder_name(&variant.label);
            for (n, v) in point {
                if !name.is_empty() {
                    name.push('_');
                }
                name += &folder_name(&format!("{n}{v}"));
            }
            if name.is_empty() {
                name = "run".into();
            }
            let values: Vec<(String, String)> = columns
                .iter()
                .map(|c| {
                    let v = scene
                        .params
                        .get(c)
                        .map(|v| v.to_string())
                        .unwrap_or_default();
                    (c.clone(), v)
                })
                .collect();
            for k in 1..=replicas.count {
                let mut scene = scene.clone();
                replicas.apply(&mut scene, k);
                planned.push(Planned {
                    name: format!("{name}{}", Replicas::suffix(k)),
                    variant: variant.label.clone(),
                    values: values.clone(),
                    replica: k,
                    scene,
                });
            }
        }
    }
    let mut names: Vec<&str> = planned.iter().map(|p| p.name.as_str()).collect();
    names.sort_unstable();
    if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
        return Err(InputError::new(
            path,
            format!("two runs of the sweep would share the folder `{}`", w[0]),
        )
        .hint("give the variants labels that differ")
        .into());
    }
    Ok(planned)
}

fn describe_point(label: &str, point: &[(String, String)]) -> String {
    let mut parts: Vec<String> = Vec::new();
    if !label.is_empty() {
        parts.push(format!("\"{label}\""));
    }
    parts.extend(point.iter().map(|(n, v)| format!("{n}={v}")));
    parts.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vary_lists_make_variants_and_the_dx_axis() {
        let vary = parse_vary(&[
            "model=ns,lans".to_string(),
            "dx=0.02,0.01".to_string(),
            "c=30,40".to_string(),
        ])
        .unwrap();
        let s = from_vary(&vary);
        assert_eq!(
            s.axes,
            vec![("dx".to_string(), vec!["0.02".into(), "0.01".into()])]
        );
        let labels: Vec<&str> = s.variants.iter().map(|v| v.label.as_str()).collect();
        assert_eq!(
            labels,
            [
                "model=ns c=30",
                "model=ns c=40",
                "model=lans c=30",
                "model=lans c=40"
            ]
        );
        assert!(parse_vary(&["dx=0.1,".to_string()]).is_err());
        assert!(parse_vary(&["dx=0.1".to_string(), "dx=0.2".to_string()]).is_err());
        assert_eq!(
            folder_name("NS + delta-SPH (Fourtakas)"),
            "ns_delta-sph_fourtakas"
        );
        assert_eq!(folder_name("NS (eq. 7)"), "ns_eq_7");
        assert_eq!(folder_name("dx0.005"), "dx0.005");
    }
}
