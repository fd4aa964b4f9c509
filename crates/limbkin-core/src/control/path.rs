//! Cartesian paths for the tip: straight lines, circular arcs and polylines through
//! waypoints, traversed at constant speed or with a trapezoidal speed profile.
//!
//! A path is a curve `x(s)` parametrized by arc length `s ∈ [0, L]` and a profile `s(t)`;
//! the desired position and velocity at time `t` are `x(s(t))` and `x'(s(t)) ṡ(t)`.

use crate::error::{Error, Result};
use crate::Real;
use nalgebra::{Unit, Vector3};

/// How the arc length advances with time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Profile<T: Real> {
    /// `ṡ = speed` from start to end (the lecture's "moving at 1 m/s").
    Constant,
    /// Accelerate at `acceleration` to `speed`, cruise, decelerate to rest (a triangle when
    /// the path is too short to reach `speed`).
    Trapezoidal {
        /// Acceleration and deceleration (m/s², > 0).
        acceleration: T,
    },
}

/// The geometry of a path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Curve<'a, T: Real> {
    /// From `start` to `end`.
    Line {
        /// Start point (base frame, m).
        start: Vector3<T>,
        /// End point.
        end: Vector3<T>,
    },
    /// A circular arc about `center` starting at `start`, turning by `angle` (rad, right
    /// hand about `normal`).
    Arc {
        /// Centre of the circle.
        center: Vector3<T>,
        /// Start point (its distance to `center` is the radius).
        start: Vector3<T>,
        /// Angle turned (rad; negative turns the other way).
        angle: T,
        /// Axis of the circle's plane.
        normal: Unit<Vector3<T>>,
    },
    /// Straight segments through `points` (at least two).
    Waypoints(&'a [Vector3<T>]),
}

/// A curve traversed at `speed` with a profile.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Path<'a, T: Real> {
    /// The geometry.
    pub curve: Curve<'a, T>,
    /// Cruise speed (m/s, > 0).
    pub speed: T,
    /// Speed profile.
    pub profile: Profile<T>,
}

/// A desired tip state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathSample<T: Real> {
    /// Position `x(s(t))`.
    pub position: Vector3<T>,
    /// Velocity `x'(s) ṡ`.
    pub velocity: Vector3<T>,
}

impl<'a, T: Real> Path<'a, T> {
    /// A straight line at constant speed.
    ///
    /// # Example: the lecture's A → B at 1 m/s
    /// ```
    /// use limbkin_core::control::path::Path;
    /// use nalgebra::Vector3;
    /// let p = Path::line(Vector3::new(2.0, 0.0, 0.0), Vector3::new(0.0, 0.0, 0.0), 1.0).unwrap();
    /// assert_eq!(p.duration(), 2.0);
    /// let s = p.sample(0.5);
    /// assert_eq!((s.position.x, s.velocity.x), (1.5, -1.0));
    /// ```
    pub fn line(start: Vector3<T>, end: Vector3<T>, speed: T) -> Result<Self> {
        Self::new(Curve::Line { start, end }, speed, Profile::Constant)
    }

    /// A path; errors on a non-positive speed or acceleration, a degenerate arc or fewer
    /// than two waypoints, and non-finite numbers.
    pub fn new(curve: Curve<'a, T>, speed: T, profile: Profile<T>) -> Result<Self> {
        let positive = |x: T| x.is_finite() && x > T::zero();
        if !positive(speed) {
            return Err(Error::InvalidArgument {
                argument: "speed",
                requirement: "must be finite and > 0",
            });
        }
        if let Profile::Trapezoidal { acceleration } = profile {
            if !positive(acceleration) {
                return Err(Error::InvalidArgument {
                    argument: "acceleration",
                    requirement: "must be finite and > 0",
                });
            }
        }
        let finite = |v: &Vector3<T>| v.iter().all(|x| x.is_finite());
        match &curve {
            Curve::Line { start, end } => {
                if !finite(start) || !finite(end) {
                    return Err(Error::NonFinite {
                        argument: "path points",
                        index: 0,
                    });
                }
            }
            Curve::Arc {
                center,
                start,
                angle,
                normal,
            } => {
                let r = start - center;
                let radial = r - normal.into_inner() * normal.dot(&r);
                if !finite(center) || !finite(start) || !angle.is_finite() || !finite(normal) {
                    return Err(Error::NonFinite {
                        argument: "arc",
                        index: 0,
                    });
                }
                if radial.norm() == T::zero()
                    || (r - radial).norm() > radial.norm() * nalgebra::convert(1e-9)
                {
                    return Err(Error::InvalidArgument {
                        argument: "arc",
                        requirement:
                            "start must lie off the centre, in the plane normal to `normal`",
                    });
                }
            }
            Curve::Waypoints(points) => {
                if points.len() < 2 {
                    return Err(Error::InvalidArgument {
                        argument: "waypoints",
                        requirement: "at least two points",
                    });
                }
                if let Some(index) = points.iter().position(|p| !finite(p)) {
                    return Err(Error::NonFinite {
                        argument: "waypoints",
                        index,
                    });
                }
            }
        }
        Ok(Self {
            curve,
            speed,
            profile,
        })
    }

    /// Arc length `L`.
    pub fn length(&self) -> T {
        match &self.curve {
            Curve::Line { start, end } => (end - start).norm(),
            Curve::Arc {
                center,
                start,
                angle,
                ..
            } => (start - center).norm() * angle.abs(),
            Curve::Waypoints(p) => p
                .windows(2)
                .fold(T::zero(), |l, w| l + (w[1] - w[0]).norm()),
        }
    }

    /// The time to traverse the path.
    pub fn duration(&self) -> T {
        let (l, v) = (self.length(), self.speed);
        match self.profile {
            Profile::Constant => l / v,
            Profile::Trapezoidal { acceleration: a } => {
                if v * v / a >= l {
                    // triangle: accelerate over half the length, decelerate over the rest
                    (T::one() + T::one()) * (l / a).sqrt()
                } else {
                    l / v + v / a
                }
            }
        }
    }

    /// Arc length and its rate at time `t` (clamped to `[0, duration]`).
    fn progress(&self, t: T) -> (T, T) {
        let (l, v, zero) = (self.length(), self.speed, T::zero());
        let two = T::one() + T::one();
        let t = if t < zero { zero } else { t };
        match self.profile {
            Profile::Constant => {
                let s = v * t;
                if s >= l {
                    (l, zero)
                } else {
                    (s, v)
                }
            }
            Profile::Trapezoidal { acceleration: a } => {
                let total = self.duration();
                if t >= total {
                    return (l, zero);
                }
                // peak speed: v, or √(a L) for a triangle
                let peak = if v * v / a >= l { (a * l).sqrt() } else { v };
                let ramp = peak / a;
                if t < ramp {
                    (a * t * t / two, a * t)
                } else if t > total - ramp {
                    let r = total - t;
                    (l - a * r * r / two, a * r)
                } else {
                    (peak * ramp / two + peak * (t - ramp), peak)
                }
            }
        }
    }

    /// Point and unit tangent at arc length `s`.
    fn at(&self, s: T) -> (Vector3<T>, Vector3<T>) {
        match &self.curve {
            Curve::Line { start, end } => {
                let d = end - start;
                let l = d.norm();
                if l == T::zero() {
                    return (*start, Vector3::zeros());
                }
                (start + d * (s / l), d / l)
            }
            Curve::Arc {
                center,
                start,
                angle,
                normal,
            } => {
                let r0 = start - center;
                let radius = r0.norm();
                let sign = if *angle < T::zero() {
                    -T::one()
                } else {
                    T::one()
                };
                let phi = sign * s / radius;
                let (sp, cp) = phi.sin_cos();
                let n = normal.into_inner();
                let b = n.cross(&r0);
                let r = r0 * cp + b * sp;
                let tangent = (b * cp - r0 * sp) * (sign / radius);
                (center + r, tangent)
            }
            Curve::Waypoints(points) => {
                let mut rest = s;
                for w in points.windows(2) {
                    let d = w[1] - w[0];
                    let l = d.norm();
                    if rest <= l && l > T::zero() {
                        return (w[0] + d * (rest / l), d / l);
                    }
                    rest -= l;
                }
                let last = points[points.len() - 1];
                (last, Vector3::zeros())
            }
        }
    }

    /// The desired position and velocity at time `t`; at rest at the end after
    /// [`duration`](Self::duration).
    pub fn sample(&self, t: T) -> PathSample<T> {
        let (s, s_dot) = self.progress(t);
        let (position, tangent) = self.at(s);
        PathSample {
            position,
            velocity: tangent * s_dot,
        }
    }
}
