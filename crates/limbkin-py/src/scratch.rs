//! Solver scratch reused per thread: the SVD of the analysis and inverse methods and the
//! IK solver are made once per thread (the caller's, or a rayon worker's) and kept, so a
//! batch of rows allocates nothing per row and repeated single calls nothing per call.
//!
//! A scratch depends on a model only through its sizes (the joints for the SVD, the joints
//! and frames for the IK solver's workspace), so one kept for another robot of the same
//! sizes is reused; otherwise it is replaced. Results never depend on what a scratch held
//! before (every solve overwrites it), so a row gives the same bits on any thread.

use limbkin_core::analysis::singularity::JacobianSvd;
use limbkin_core::control::ik::{IkConfig, IkSolver};
use limbkin_core::Model;
use std::cell::RefCell;

/// An IK solver and the sizes (dof, frames) of the models it fits.
struct Ik {
    sizes: (usize, usize),
    solver: IkSolver<f64>,
}

thread_local! {
    static SVD: RefCell<Option<JacobianSvd<f64>>> = const { RefCell::new(None) };
    static IK: RefCell<Option<Ik>> = const { RefCell::new(None) };
}

/// Runs `f` with this thread's SVD scratch for `model`.
pub(crate) fn with_svd<R>(model: &Model<f64>, f: impl FnOnce(&mut JacobianSvd<f64>) -> R) -> R {
    SVD.with_borrow_mut(|slot| {
        if !matches!(slot, Some(svd) if svd.shape().1 == model.dof()) {
            *slot = None;
        }
        f(slot.get_or_insert_with(|| JacobianSvd::new(model)))
    })
}

/// Runs `f` with this thread's IK solver for `model`, its options set to `config`.
pub(crate) fn with_ik<R>(
    model: &Model<f64>,
    config: IkConfig<f64>,
    f: impl FnOnce(&mut IkSolver<f64>) -> R,
) -> R {
    let sizes = (model.dof(), model.frames().len());
    IK.with_borrow_mut(|slot| {
        if !matches!(slot, Some(ik) if ik.sizes == sizes) {
            *slot = None;
        }
        let ik = slot.get_or_insert_with(|| Ik {
            sizes,
            solver: IkSolver::new(model, config),
        });
        ik.solver.config = config;
        f(&mut ik.solver)
    })
}
