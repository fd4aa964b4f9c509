//! External wrenches applied to frames, brought to the body frames the recursions use.

use crate::error::{Error, Result};
use crate::model::frame::FrameId;
use crate::model::{Model, Reference};
use crate::spatial::force::Force;
use crate::storage::Storage;
use crate::workspace::KinematicsData;
use crate::Real;

/// A wrench the environment applies to the body carrying `frame`.
///
/// `reference` says how `wrench` is given: [`Reference::Local`] (frame axes, moment about
/// the frame origin), [`Reference::LocalWorldAligned`] (base axes, moment about the frame
/// origin) or [`Reference::World`] (base axes, moment about the base origin).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExternalWrench<T: Real> {
    /// Where the wrench acts.
    pub frame: FrameId,
    /// Force and moment `[f; n]`.
    pub wrench: Force<T>,
    /// How the wrench is expressed.
    pub reference: Reference,
}

impl<T: Real> ExternalWrench<T> {
    /// A wrench at `frame` expressed in `reference`.
    pub fn new(frame: FrameId, wrench: Force<T>, reference: Reference) -> Self {
        Self {
            frame,
            wrench,
            reference,
        }
    }
}

/// Fills `out[i]` (per body, body frames) from `f_ext`; needs `kin.o_m_i` (forward
/// kinematics). Wrenches on frames of the fixed base are ignored (the base does not move).
pub(crate) fn gather_external<T: Real, S: Storage>(
    model: &Model<T, S>,
    kin: &KinematicsData<T, S>,
    f_ext: &[ExternalWrench<T>],
    out: &mut [Force<T>],
) -> Result<()> {
    for f in out.iter_mut() {
        *f = Force::zero();
    }
    for w in f_ext {
        let frame = model.frame(w.frame)?;
        let (l, a) = (&w.wrench.linear, &w.wrench.angular);
        if !l.iter().chain(a.iter()).all(|x| x.is_finite()) {
            return Err(Error::NonFinite {
                argument: "f_ext",
                index: w.frame.0,
            });
        }
        if frame.parent == 0 {
            continue;
        }
        let in_joint = match w.reference {
            Reference::Local => frame.placement.act_force(&w.wrench),
            Reference::LocalWorldAligned => {
                let r = kin.o_m_i[frame.parent].rotation * frame.placement.rotation;
                let local = Force::new(r.tr_mul(l), r.tr_mul(a));
                frame.placement.act_force(&local)
            }
            Reference::World => kin.o_m_i[frame.parent].act_inv_force(&w.wrench),
        };
        out[frame.parent] += in_joint;
    }
    Ok(())
}
