//! PNG plots of simulation results, drawn with `plotters` on its bitmap backend.
//!
//! Two kinds of figure are produced:
//!
//! * [`line_plot`]: an x-y chart (1024x720 px) of several labelled curves — time
//!   histories such as slamming force, pressure probes or free-surface elevation,
//!   optionally on log-log axes (convergence studies). It has a title, axis labels,
//!   a light grid and a legend.
//! * [`particle_snapshot`]: a picture of the particles at one instant. Fluid
//!   particles are dots coloured by a scalar field (viridis colour map, with a
//!   vertical colour bar), wall particles are grey dots and rigid-body outlines are
//!   black closed polylines. Both axes are in metres and share one scale, so the
//!   geometry is never distorted.
//!
//! The text font (DejaVu Sans) is compiled into the binary and registered with
//! plotters as `"sans-serif"` the first time a plot is drawn; no system font
//! library is needed. Call [`register_embedded_font`] yourself if other code draws
//! text with plotters before any plot here has been made.
//!
//! Plotting never panics on bad data: non-finite values are skipped, empty inputs
//! produce a valid PNG saying "no data", and every failure (unwritable file,
//! drawing error) comes back as a [`PlotError`] naming the file.

mod axes;
mod colour;
mod lines;
mod particles;

pub use lines::line_plot;
pub use particles::particle_snapshot;

use std::error::Error;
use std::fmt;
use std::panic::{self, AssertUnwindSafe};
use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// How a curve is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Style {
    /// A solid line through the points.
    Line,
    /// A filled circle at each point, no connecting line.
    Markers,
    /// A dashed line through the points.
    Dashed,
    /// A solid line with a filled circle at each point.
    LineMarkers,
}

/// One labelled data series on a line plot.
#[derive(Clone, Debug)]
pub struct Curve {
    /// Legend entry; an empty label leaves the curve out of the legend.
    pub label: String,
    /// The (x, y) data, drawn in the given order.
    pub points: Vec<(f64, f64)>,
    /// How the curve is drawn.
    pub style: Style,
    /// Text written beside each point (empty: none), e.g. a resolution.
    pub point_labels: Vec<String>,
    /// Vertical bars (x, y_low, y_high) in the curve's colour, e.g. the
    /// range of a run's replicas (empty: none).
    pub bars: Vec<(f64, f64, f64)>,
}

/// A plot failed to draw or write; the message names the file.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotError(pub String);

impl fmt::Display for PlotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for PlotError {}

// ---------------------------------------------------------------------------
// Font
// ---------------------------------------------------------------------------

/// DejaVu Sans, embedded so that plotting works without any system fonts.
static DEJAVU_SANS: &[u8] = include_bytes!("../../../assets/DejaVuSans.ttf");

/// Font family name under which the embedded font is registered.
const FONT: &str = "sans-serif";

/// Whether registering the embedded font succeeded (set once).
static FONT_REGISTERED: OnceLock<bool> = OnceLock::new();

/// Registers the embedded DejaVu Sans font with plotters as `"sans-serif"`.
///
/// Idempotent and thread-safe: only the first call does any work. The plotting
/// functions in this module call it themselves; call it directly only when other
/// code (e.g. criterion benches) draws text with plotters.
pub fn register_embedded_font() {
    font_is_registered();
}

/// Registers the font if that has not happened yet and reports whether it worked.
fn font_is_registered() -> bool {
    *FONT_REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, DEJAVU_SANS).is_ok()
    })
}

// ---------------------------------------------------------------------------
// Shared helpers
// ---------------------------------------------------------------------------

/// Errors from the drawing code before the file name is attached.
type DrawResult = Result<(), Box<dyn Error>>;

/// The bitmap drawing area every plot is drawn on.
type Canvas<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// Runs `draw` (which renders and writes `path`), turning failures — including an
/// unexpected panic inside the plotting library — into a [`PlotError`].
fn write_plot(path: &Path, draw: impl FnOnce() -> DrawResult) -> Result<(), PlotError> {
    let fail = |why: String| PlotError(format!("could not write plot {}: {why}", path.display()));

    let is_png = path
        .extension()
        .and_then(|ext| ext.to_str())
        .is_some_and(|ext| ext.eq_ignore_ascii_case("png"));
    if !is_png {
        return Err(fail("the file name must end in .png".into()));
    }
    if !font_is_registered() {
        return Err(fail("the embedded font could not be loaded".into()));
    }
    match panic::catch_unwind(AssertUnwindSafe(draw)) {
        Ok(Ok(())) => Ok(()),
        Ok(Err(e)) => Err(fail(e.to_string())),
        Err(_) => Err(fail("the plotting library panicked".into())),
    }
}

/// Draws `text` centred on a pixel position of `area`.
fn draw_centred_text(area: &Canvas, text: &str, size: f64, at: (i32, i32)) -> DrawResult {
    let style = (FONT, size)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Center, VPos::Center));
    area.draw_text(text, &style, at)?;
    Ok(())
}

/// Fills `root` with a title and a centred "no data" notice.
fn draw_no_data(root: &Canvas, title: &str, title_size: f64, title_height: u32) -> DrawResult {
    let (w, h) = root.dim_in_pixel();
    draw_centred_text(
        root,
        title,
        title_size,
        ((w / 2) as i32, (title_height / 2) as i32),
    )?;
    draw_centred_text(root, "no data", 24.0, ((w / 2) as i32, (h / 2) as i32))?;
    Ok(())
}

#[cfg(test)]
pub(super) mod testing {
    use std::path::{Path, PathBuf};

    const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1a, b'\n'];

    /// A fresh directory for one test's output, of its own directly under
    /// the temporary directory. (A parent shared by the tests of a process,
    /// removed by whichever test emptied it last, raced with a test creating
    /// its own directory in it: "No such file or directory", 24 December.)
    pub fn scratch_dir(test: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!(
            "splashdown-plot-tests-{}-{test}",
            std::process::id()
        ));
        std::fs::create_dir_all(&dir).expect("create scratch directory");
        dir
    }

    /// Removes a passing test's output (a failing test leaves it for inspection).
    pub fn clean_up(dir: &Path) {
        std::fs::remove_dir_all(dir).ok();
    }

    pub fn assert_png(path: &Path) {
        let bytes = std::fs::read(path).expect("plot file was written");
        assert!(
            bytes.starts_with(&PNG_SIGNATURE),
            "{} is not a PNG",
            path.display()
        );
    }
}

#[cfg(test)]
mod tests {
    use super::testing::{clean_up, scratch_dir};
    use super::*;

    #[test]
    fn failures_name_the_file() {
        let path = scratch_dir("errors").join("no-such-dir").join("plot.png");
        let err = line_plot(&path, "t", "x", "y", &[], false).unwrap_err();
        assert!(err.to_string().contains("plot.png"), "{err}");
        let not_png = scratch_dir("errors").join("plot.svg");
        assert!(particle_snapshot(
            &not_png,
            "t",
            std::iter::empty(),
            "p",
            None,
            std::iter::empty(),
            &[],
            0.1
        )
        .is_err());
        clean_up(&scratch_dir("errors"));
    }
}
