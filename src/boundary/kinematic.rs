//! The kinematic condition of an impermeable tank wall (docs/method.md
//! eq. 8.10): fluid does not flow through the tank's floor and side walls,
//! nor into the walls' tops where a splash lands on them (`faces`).
//!
//! An extrapolating wall (Adami, mDBC) pushes fluid back with the
//! pressure it extrapolates from that fluid. A thin sheet of fluid
//! running at a wall has a pressure near zero, so the wall has nothing
//! to push with, and a particle of the sheet can pass through the face
//! (measured: the dam break's run-up, 0.25 dx past the far wall at
//! t = 0.22 s). The condition is then imposed on the velocity instead:
//! at the half-step kick, a fluid particle at distance d >= 0 inside a
//! face that would cross it within the step keeps only the normal speed
//! that brings it to the face, d / dt; its tangential velocity is kept.
//! One at the face (d = 0, or an ulp past it) slides along it.
//! It only removes kinetic energy, never adds any, and acts on no
//! particle that stays inside the tank: the runs that never bring a
//! particle to a face are bit for bit as without it. How many
//! particle-steps it limited, a run reports (`summary.json`
//! `wall_corrections`).

use super::faces::Faces;
use crate::dim::Vector;

/// The tank's inner faces (`Scene::tank_faces`), made impermeable: the
/// floor, the side walls below their top (the tank is open above), and
/// the walls' top faces, where a splash over a wall lands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Impermeable {
    pub faces: Faces,
    /// How far past a face (m) a particle still counts as at it: the
    /// round-off of a drift onto the face leaves it up to an ulp beyond.
    pub slack: f64,
}

impl Impermeable {
    /// Limits the velocity `u` of a fluid particle at `x` so that a drift
    /// of `dt` does not take it through a face it is inside of (eq. 8.10):
    /// u_n <= d / dt toward each face. Returns whether it changed `u`.
    #[inline]
    pub fn limit(&self, x: &Vector, u: &mut Vector, dt: f64) -> bool {
        let mut changed = false;
        // d: the distance inside the face; approach: the speed toward it.
        // A particle the drift's round-off left just past the face (d < 0,
        // within `slack`) may not go further; one further out is not the
        // tank's (the health check reports it).
        let slack = self.slack;
        let mut hold = |d: f64, approach: f64| -> Option<f64> {
            (d >= -slack && approach * dt > d.max(0.0)).then(|| {
                changed = true;
                d.max(0.0) / dt
            })
        };
        if let Some(s) = hold(self.faces.above_floor(x), -u.y) {
            u.y = -s;
        }
        if let Some((back, far)) = self.faces.inside_sides(x) {
            if let Some(s) = hold(back, -u.x) {
                u.x = -s;
            }
            if let Some(s) = hold(far, u.x) {
                u.x = s;
            }
        }
        if let Some(d) = self.faces.above_wall_tops(x) {
            if let Some(s) = hold(d, -u.y) {
                u.y = -s;
            }
        }
        changed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const WALLS: Impermeable = Impermeable {
        faces: Faces {
            x0: 0.0,
            y0: 0.0,
            x1: 1.0,
            top: 0.5,
            thickness: 0.015,
        },
        slack: 1e-6,
    };

    #[test]
    fn a_particle_about_to_cross_the_floor_reaches_it_and_keeps_its_slide() {
        let (x, dt) = (Vector::new(0.5, 0.002), 1e-3);
        let mut u = Vector::new(0.7, -3.0);
        assert!(WALLS.limit(&x, &mut u, dt));
        assert_eq!(u, Vector::new(0.7, -2.0));
        assert!(x.y + dt * u.y >= -1e-15);
    }

    #[test]
    fn a_particle_left_an_ulp_past_the_floor_slides_along_it() {
        let mut u = Vector::new(0.7, -3.0);
        assert!(WALLS.limit(&Vector::new(0.5, -1e-20), &mut u, 1e-3));
        assert_eq!(u, Vector::new(0.7, 0.0));
    }

    #[test]
    fn side_walls_hold_below_their_top_only() {
        let dt = 1e-3;
        let mut u = Vector::new(5.0, 0.0);
        assert!(WALLS.limit(&Vector::new(0.999, 0.2), &mut u, dt));
        assert!((u.x - 1.0).abs() < 1e-9);
        let mut u = Vector::new(5.0, 0.0);
        assert!(!WALLS.limit(&Vector::new(0.999, 0.6), &mut u, dt));
        assert_eq!(u.x, 5.0);
        let mut u = Vector::new(-5.0, 0.0);
        assert!(WALLS.limit(&Vector::new(0.001, 0.2), &mut u, dt));
        assert!((u.x + 1.0).abs() < 1e-9);
    }

    /// A splash over the back wall lands on its top and slides there.
    #[test]
    fn a_particle_landing_on_a_wall_top_stays_on_it() {
        let (x, dt) = (Vector::new(-0.01, 0.501), 1e-3);
        let mut u = Vector::new(-0.5, -2.0);
        assert!(WALLS.limit(&x, &mut u, dt));
        assert!((u.y + 1.0).abs() < 1e-9 && u.x == -0.5, "{u:?}");
    }

    #[test]
    fn particles_that_stay_inside_or_move_away_are_left_alone() {
        let dt = 1e-3;
        for (x, u) in [
            (Vector::new(0.5, 0.01), Vector::new(0.0, -9.9)),
            (Vector::new(0.5, 0.001), Vector::new(0.0, 3.0)),
            (Vector::new(0.001, 0.2), Vector::new(2.0, 0.0)),
            // Past a face: the health check's to report.
            (Vector::new(1.01, 0.2), Vector::new(1.0, 0.0)),
        ] {
            let mut v = u;
            assert!(!WALLS.limit(&x, &mut v, dt), "{x:?} {u:?}");
            assert_eq!(v, u);
        }
    }
}
