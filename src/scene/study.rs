//! What a scene says about the jobs that run it many times: the sweep it
//! stands for (`sweep(...)`) and, as a stability case, the verdict it
//! expects (`expect(...)`, `expect_final(...)`, `expect_max(...)`, `variant(...)`).

use super::params::Overrides;
use super::Line;

/// One variant of a sweep: a legend label and the parameters it sets.
#[derive(Clone, Debug, PartialEq)]
pub struct Variant {
    pub label: String,
    pub set: Overrides,
}

/// A sweep: every variant at every combination of the axes' values.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sweep {
    /// At least one; a sweep without variants has one with no label.
    pub variants: Vec<Variant>,
    /// (parameter, values), in name order (a Rhai map keeps its keys sorted).
    pub axes: Vec<(String, Vec<String>)>,
    pub line: Line,
}

/// The verdict a stability case must get (by default: healthy).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Expect {
    /// The run must be reported unstable (else: must stay healthy).
    pub unstable: bool,
    /// Text the reason must contain (unstable runs only).
    pub reason: Option<String>,
    pub line: Line,
}

impl Expect {
    pub fn verdict(&self) -> &'static str {
        if self.unstable {
            "unstable"
        } else {
            "ok"
        }
    }
}

/// Which value of a series column a bound is on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BoundOf {
    /// The last row's (`expect_final`).
    Final,
    /// The largest over the run (`expect_max`).
    Max,
}

/// A bound on a series column: `min <= value <= max`.
#[derive(Clone, Debug, PartialEq)]
pub struct SeriesBound {
    pub column: String,
    pub of: BoundOf,
    pub min: f64,
    pub max: f64,
    pub line: Line,
}

impl SeriesBound {
    /// The bounded value of a column's values (None: no rows).
    pub fn value(&self, values: &[f64]) -> Option<f64> {
        match self.of {
            BoundOf::Final => values.last().copied(),
            BoundOf::Max => values.iter().copied().reduce(f64::max),
        }
    }

    /// None when the column's values keep the bound, else what is wrong.
    pub fn violation(&self, values: &[f64]) -> Option<String> {
        let what = match self.of {
            BoundOf::Final => "at the end",
            BoundOf::Max => "at its largest",
        };
        match self.value(values) {
            None => Some(format!("{}: no value", self.column)),
            Some(v) if v >= self.min && v <= self.max => None,
            Some(v) => Some(format!(
                "{} = {v:.4e} {what}, outside [{:e}, {:e}]",
                self.column, self.min, self.max
            )),
        }
    }
}

/// One stability case a scene stands for: its parameters and verdict.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    pub name: String,
    pub set: Overrides,
    pub expect: Expect,
    pub line: Line,
}
