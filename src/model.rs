//! The model a scene solves: the seed's plain WCSPH ("SPH-NS", docs/method.md
//! §1) or its LANS-alpha variant ("SPH-LANS", §2), each with the optional
//! stabilisers practitioners add. The default is the seed's case as
//! published: NS, no stabiliser.

/// The form of the LANS extra term (docs/method.md §2, eqs. 17-18).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LansForm {
    /// As written in the seed: sum_b V_b [1/2 |ubar_b|^2 - u_a . ubar_b] grad_a W_ab.
    Paper,
    /// The same with the particle's own bracket subtracted inside the sum,
    /// so that it vanishes for a uniform field near a free surface too.
    Difference,
}

/// The velocity particles move with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Advect {
    /// The momentum velocity u (the usual SPH choice).
    U,
    /// The filtered velocity ubar (eq. 9 read literally: du/dt + ubar . grad u).
    Ubar,
}

/// The LANS-alpha modification with alpha = 0 (docs/method.md §2).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Lans {
    pub form: LansForm,
    pub advect: Advect,
    /// Divide the filter (eq. 15) by its own sum of weights, sum_b V_b W_ab.
    pub shepard: bool,
}

impl Default for Lans {
    /// The seed's reading: the term as written, particles moving with u,
    /// the filter as in eq. 15.
    fn default() -> Self {
        Lans {
            form: LansForm::Paper,
            advect: Advect::U,
            shepard: false,
        }
    }
}

impl LansForm {
    pub const NAMES: [&'static str; 2] = ["paper", "difference"];
    pub fn name(&self) -> &'static str {
        match self {
            LansForm::Paper => "paper",
            LansForm::Difference => "difference",
        }
    }
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "paper" => Some(LansForm::Paper),
            "difference" => Some(LansForm::Difference),
            _ => None,
        }
    }
}

impl Advect {
    pub const NAMES: [&'static str; 2] = ["u", "ubar"];
    pub fn name(&self) -> &'static str {
        match self {
            Advect::U => "u",
            Advect::Ubar => "ubar",
        }
    }
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "u" => Some(Advect::U),
            "ubar" => Some(Advect::Ubar),
            _ => None,
        }
    }
}

/// Which density-diffusion (delta-SPH) term the continuity equation gets.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DiffusionScheme {
    /// Molteni & Colagrossi (2009): diffuses the total density.
    Molteni,
    /// Fourtakas et al. (2019): diffuses the dynamic density (the density
    /// less its hydrostatic part), so still water stays stratified.
    Fourtakas,
}

impl DiffusionScheme {
    pub const NAMES: [&'static str; 2] = ["molteni", "fourtakas"];
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "molteni" => Some(DiffusionScheme::Molteni),
            "fourtakas" => Some(DiffusionScheme::Fourtakas),
            _ => None,
        }
    }
    pub fn name(&self) -> &'static str {
        match self {
            DiffusionScheme::Molteni => "molteni",
            DiffusionScheme::Fourtakas => "fourtakas",
        }
    }
}

/// Density diffusion: the scheme and its coefficient delta (0.1 is usual).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct DensityDiffusion {
    pub scheme: DiffusionScheme,
    pub delta: f64,
}

/// The equations a scene solves.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Model {
    /// `None`: SPH-NS, eq. 7 alone. `Some`: SPH-LANS, eq. 7 plus eq. 17.
    pub lans: Option<Lans>,
    pub density_diffusion: Option<DensityDiffusion>,
    /// Monaghan's (1992) artificial viscosity coefficient alpha.
    pub artificial_viscosity: Option<f64>,
    /// XSPH (Monaghan 1989) coefficient epsilon.
    pub xsph: Option<f64>,
    /// Particle shifting (docs/method.md eq. 7.5): its coefficient A.
    pub shifting: Option<f64>,
}

impl Model {
    /// "ns" or "lans".
    pub fn name(&self) -> &'static str {
        if self.lans.is_some() {
            "lans"
        } else {
            "ns"
        }
    }

    /// Whether the velocity filter pass runs: LANS needs ubar, XSPH its
    /// smoothed velocity difference, shifting its concentration gradient.
    pub fn filter_pass(&self) -> bool {
        self.lans.is_some() || self.xsph.is_some() || self.shifting.is_some()
    }

    /// Whether particles drift with a corrected velocity (ubar, XSPH or
    /// shifting).
    pub fn drift_correction(&self) -> bool {
        self.xsph.is_some()
            || self.shifting.is_some()
            || self.lans.is_some_and(|l| l.advect == Advect::Ubar)
    }

    /// A short label of the variant, e.g. "lans(difference, ubar, shepard) + delta-SPH fourtakas 0.1".
    pub fn label(&self) -> String {
        let mut s = match self.lans {
            None => "ns".to_string(),
            Some(l) => {
                let shepard = if l.shepard { ", shepard" } else { "" };
                format!(
                    "lans({}, advect {}{shepard})",
                    l.form.name(),
                    l.advect.name()
                )
            }
        };
        if let Some(d) = self.density_diffusion {
            s += &format!(" + delta-SPH {} {}", d.scheme.name(), d.delta);
        }
        if let Some(a) = self.artificial_viscosity {
            s += &format!(" + artificial viscosity {a}");
        }
        if let Some(e) = self.xsph {
            s += &format!(" + XSPH {e}");
        }
        if let Some(a) = self.shifting {
            s += &format!(" + shifting {a}");
        }
        s
    }
}
