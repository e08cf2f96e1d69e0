//! Equations of state: pressure from density.

/// Which equation of state a scene uses.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Eos {
    /// The seed's linear law (docs/method.md eq. 8): P = c^2 (rho - rho0).
    Linear,
    /// Tait's law: P = rho0 c^2 / gamma ((rho/rho0)^gamma - 1), gamma = 7.
    Tait,
}

/// Tait's exponent for water.
pub const TAIT_GAMMA: f64 = 7.0;

impl Eos {
    pub const NAMES: [&'static str; 2] = ["linear", "tait"];

    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "linear" => Some(Eos::Linear),
            "tait" => Some(Eos::Tait),
            _ => None,
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            Eos::Linear => "linear",
            Eos::Tait => "tait",
        }
    }

    /// Pressure (Pa) at density `rho`, reference density `rho0` and sound speed `c`.
    #[inline(always)]
    pub fn pressure(&self, rho: f64, rho0: f64, c: f64) -> f64 {
        match self {
            Eos::Linear => c * c * (rho - rho0),
            Eos::Tait => rho0 * c * c / TAIT_GAMMA * ((rho / rho0).powf(TAIT_GAMMA) - 1.0),
        }
    }

    /// The density at which the pressure is `p` (the inverse of `pressure`),
    /// used to set the initial hydrostatic state.
    pub fn density(&self, p: f64, rho0: f64, c: f64) -> f64 {
        match self {
            Eos::Linear => rho0 + p / (c * c),
            Eos::Tait => rho0 * (1.0 + TAIT_GAMMA * p / (rho0 * c * c)).powf(1.0 / TAIT_GAMMA),
        }
    }

    /// Elastic energy per unit mass stored at density `rho` (J/kg), the
    /// integral of P / rho^2 d rho from rho0: what compression costs.
    pub fn elastic_energy(&self, rho: f64, rho0: f64, c: f64) -> f64 {
        match self {
            // int c^2 (r - rho0) / r^2 dr = c^2 (ln(rho/rho0) + rho0/rho - 1)
            Eos::Linear => c * c * ((rho / rho0).ln() + rho0 / rho - 1.0),
            // int B ((r/rho0)^g - 1) / r^2 dr, B = rho0 c^2 / g
            Eos::Tait => {
                let g = TAIT_GAMMA;
                let b = rho0 * c * c / g;
                let x = rho / rho0;
                b / rho0 * ((x.powf(g - 1.0) - 1.0) / (g - 1.0) + 1.0 / x - 1.0)
            }
        }
    }
}
