//! Scratch reused per thread: the algorithms' workspace, the SVD of the analysis and
//! inverse methods and the IK solver are made once per thread (the caller's, or a rayon
//! worker's) and kept, so a batch of rows allocates nothing per row or per task, and
//! repeated single calls nothing per call.
//!
//! Thread-local, not a lock per robot: a single call then takes its workspace with a
//! thread-local lookup and a non-atomic `RefCell` flag, where a `Mutex` cost two locked
//! instructions per call (about 10 ns of a 0.2 µs call, `perf annotate`).
//!
//! A scratch depends on a model only through its sizes (the joints for the SVD, the joints
//! and frames for the IK solver's workspace), so one kept for another robot of the same
//! sizes is reused; otherwise it is replaced. Results never depend on what a scratch held
//! before (every solve overwrites it), so a row gives the same bits on any thread.

use limbkin_core::analysis::singularity::JacobianSvd;
use limbkin_core::control::ik::{IkConfig, IkSolver};
use limbkin_core::{Model, Workspace};
use std::cell::RefCell;

/// An IK solver and the sizes (dof, frames) of the models it fits.
struct Ik {
    sizes: (usize, usize),
    solver: IkSolver<f64>,
}

thread_local! {
    static WORKSPACE: RefCell<Option<Box<Workspace<f64>>>> = const { RefCell::new(None) };
    static SVD: RefCell<Option<JacobianSvd<f64>>> = const { RefCell::new(None) };
    static IK: RefCell<Option<Ik>> = const { RefCell::new(None) };
}

/// Runs `f` with this thread's workspace for `model` (kept for the next call of any model
/// of the same sizes). A nested call on the same thread — a progress bar or callback that
/// calls back into limbkin — finds it in use and computes with a fresh one.
pub(crate) fn with_workspace<R>(model: &Model<f64>, f: impl FnOnce(&mut Workspace<f64>) -> R) -> R {
    let fits =
        |w: &Workspace<f64>| w.dof() == model.dof() && w.kin.o_m_f.len() == model.frames().len();
    let kept = WORKSPACE.with(|cell| {
        cell.try_borrow_mut()
            .ok()
            .map(|mut slot| match slot.take() {
                Some(w) if fits(&w) => w,
                _ => Box::new(Workspace::new(model)),
            })
    });
    match kept {
        Some(mut ws) => {
            let result = f(&mut ws);
            // put it back (unless a nested call refilled the slot meanwhile)
            WORKSPACE.with(|cell| {
                if let Ok(mut slot) = cell.try_borrow_mut() {
                    slot.get_or_insert(ws);
                }
            });
            result
        }
        None => f(&mut Workspace::new(model)),
    }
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
