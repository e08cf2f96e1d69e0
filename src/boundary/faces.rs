//! Where the tank's walls are: its inner faces and the solid behind them.
//!
//! The floor y = y0 and the side walls x = x0 and x = x1, which stand up
//! to y = top, where each has a top face; the tank is open above. Behind each face lies the wall's
//! solid, `thickness` deep (its layers of particles, `layout`). The
//! kinematic condition (eq. 8.10, `kinematic`), the health check of a
//! particle through a wall (`health`) and body-wall contact (`contact`)
//! all read the walls from here, so they agree on where a wall is.

use crate::dim::Vector;

/// A tank's inner faces and the thickness of the solid behind them (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Faces {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub top: f64,
    pub thickness: f64,
}

impl Faces {
    /// How far (m) `x` lies above the floor (negative below it).
    #[inline]
    pub fn above_floor(&self, x: &Vector) -> f64 {
        x.y - self.y0
    }

    /// How far (m) `x` lies inside the back wall x = x0 and the far wall
    /// x = x1 (negative beyond a wall), if it is below their top; above
    /// it the side walls are not in the way.
    #[inline]
    pub fn inside_sides(&self, x: &Vector) -> Option<(f64, f64)> {
        (x.y <= self.top).then(|| (x.x - self.x0, self.x1 - x.x))
    }

    /// How far (m) `x` lies above the top y = top of a side wall, if it is
    /// over one (within the wall's thickness behind its face): water that
    /// splashes over a wall can land there.
    #[inline]
    pub fn above_wall_tops(&self, x: &Vector) -> Option<f64> {
        let t = self.thickness;
        let over = (x.x < self.x0 && x.x >= self.x0 - t) || (x.x > self.x1 && x.x <= self.x1 + t);
        over.then(|| x.y - self.top)
    }

    /// How deep (m) `x` lies in the walls' solid: its distance to the
    /// solid's nearest surface (an inner face, a wall's top, an outer
    /// face); negative outside the solid. A particle over a side wall, one
    /// resting on a wall's top, or one that went over a wall and slides
    /// down its outer face is not in it (one fallen outside the tank is
    /// the domain limit's to see).
    pub fn depth_in_walls(&self, x: &Vector) -> f64 {
        let t = self.thickness;
        // Past the inner faces: the largest of the three (zero or less
        // for a point in the tank).
        let past = (self.x0 - x.x).max(x.x - self.x1).max(self.y0 - x.y);
        // To the other surfaces: the walls' top, the outer faces.
        let other = (self.top - x.y)
            .min(x.x - (self.x0 - t))
            .min(self.x1 + t - x.x)
            .min(x.y - (self.y0 - t));
        past.min(other)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FACES: Faces = Faces {
        x0: 0.0,
        y0: 0.0,
        x1: 1.0,
        top: 0.5,
        thickness: 0.015,
    };

    /// Through a side wall below its top counts; over it does not, nor
    /// does a particle resting on a wall's top; the floor counts at any x
    /// under the tank.
    #[test]
    fn only_a_point_inside_the_solid_is_in_the_walls() {
        let d = |x, y| FACES.depth_in_walls(&Vector::new(x, y));
        assert!((d(1.002, 0.4) - 0.002).abs() < 1e-12);
        assert!((d(-0.003, 0.2) - 0.003).abs() < 1e-12);
        assert!((d(0.5, -0.005) - 0.005).abs() < 1e-12);
        // On the back wall's top, an ulp under it, 3 dx beyond its face:
        // the splash of a dam break lands there.
        assert!(d(-0.0141, 0.5 - 1e-6) <= 1e-6);
        assert!(d(1.002, 0.6) < 0.0);
        assert!(
            d(-0.3, 0.2) < 0.0,
            "fallen outside the tank: not in the wall"
        );
        assert!(d(0.5, 0.2) < 0.0);
        assert!(d(0.0005, 0.0005) < 0.0);
    }

    #[test]
    fn side_walls_stand_up_to_their_top() {
        assert_eq!(
            FACES.inside_sides(&Vector::new(0.25, 0.1)),
            Some((0.25, 0.75))
        );
        assert_eq!(FACES.inside_sides(&Vector::new(0.25, 0.6)), None);
        assert_eq!(FACES.above_floor(&Vector::new(0.25, -0.1)), -0.1);
        let top = |x, y| FACES.above_wall_tops(&Vector::new(x, y));
        assert!((top(-0.01, 0.52).unwrap() - 0.02).abs() < 1e-12);
        assert!((top(1.01, 0.49).unwrap() + 0.01).abs() < 1e-12);
        assert_eq!(top(-0.02, 0.52), None);
        assert_eq!(top(0.5, 0.52), None);
    }
}
