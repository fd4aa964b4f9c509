//! Running one algorithm over a batch of states: GIL released, rayon above a threshold,
//! each row computed by exactly the code of a single call (so results are bit-identical).

use limbkin_core::{Model, Workspace};
use pyo3::prelude::*;
use rayon::prelude::*;
use std::sync::{Arc, Mutex};

/// Below this many rows one thread does the work (spawning costs more than it saves).
const PARALLEL_THRESHOLD: usize = 256;
/// Rows per rayon task at least, so that a task amortizes its workspace.
const MIN_ROWS_PER_TASK: usize = 64;
/// Tasks per thread of a large batch: enough that a thread slowed by other work does not
/// hold up the call, few enough that workspaces and task hand-offs cost nothing per row.
const TASKS_PER_THREAD: usize = 4;

/// Workspaces kept for reuse by single calls (one per concurrently calling thread), boxed
/// so that taking one out and putting it back moves a pointer, not the whole struct.
#[derive(Default)]
#[allow(clippy::vec_box)] // intended: pop/push move a pointer, not the (large) workspace
pub struct WorkspacePool(Mutex<Vec<Box<Workspace<f64>>>>);

impl WorkspacePool {
    /// Runs `f` with a workspace of `model` taken from the pool (or made), then returns it.
    pub fn with<R>(&self, model: &Model<f64>, f: impl FnOnce(&mut Workspace<f64>) -> R) -> R {
        let taken = self.0.lock().map(|mut p| p.pop()).unwrap_or(None);
        let mut ws = taken
            .filter(|w| w.dof() == model.dof() && w.kin.o_m_f.len() == model.frames().len())
            .unwrap_or_else(|| Box::new(Workspace::new(model)));
        let r = f(&mut ws);
        if let Ok(mut p) = self.0.lock() {
            p.push(ws);
        }
        r
    }
}

/// limbkin's own rayon pool, tagged with the process that made it. A process forked from
/// one that used the pool (Python's `multiprocessing` default on Linux) inherits the pool
/// without its threads: it would wait forever, so it makes a new pool and leaks the old.
static POOL: Mutex<Option<(u32, Arc<rayon::ThreadPool>)>> = Mutex::new(None);

fn thread_pool() -> Option<Arc<rayon::ThreadPool>> {
    let pid = std::process::id();
    let mut slot = POOL.lock().ok()?;
    if let Some((owner, pool)) = slot.as_ref() {
        if *owner == pid {
            return Some(pool.clone());
        }
    }
    if let Some(inherited) = slot.take() {
        std::mem::forget(inherited); // its worker threads do not exist in this process
    }
    let pool = Arc::new(rayon::ThreadPoolBuilder::new().build().ok()?);
    *slot = Some((pid, pool.clone()));
    Some(pool)
}

/// Fills `out` (rows of `stride` values) with `f(model, ws, row, out_row)` for `rows` rows.
pub fn run<F>(
    py: Python<'_>,
    model: &Model<f64>,
    pool: &WorkspacePool,
    rows: usize,
    out: &mut [f64],
    stride: usize,
    f: F,
) -> limbkin_core::Result<()>
where
    F: Fn(&Model<f64>, &mut Workspace<f64>, usize, &mut [f64]) -> limbkin_core::Result<()> + Sync,
{
    debug_assert_eq!(out.len(), rows * stride);
    if rows <= 1 {
        return pool.with(model, |ws| {
            (0..rows).try_for_each(|i| f(model, ws, i, &mut out[i * stride..(i + 1) * stride]))
        });
    }
    py.detach(|| {
        let parallel = if rows < PARALLEL_THRESHOLD || stride == 0 {
            None
        } else {
            thread_pool()
        };
        if let Some(threads) = parallel {
            // a few tasks per thread (load balance on a shared machine), each with one
            // workspace for all its rows
            let tasks = threads.current_num_threads() * TASKS_PER_THREAD;
            let rows_per_task = rows.div_ceil(tasks).max(MIN_ROWS_PER_TASK);
            threads.install(|| {
                out.par_chunks_mut(stride * rows_per_task)
                    .enumerate()
                    .try_for_each(|(task, chunk)| {
                        let mut ws = Workspace::new(model);
                        let first = task * rows_per_task;
                        chunk
                            .chunks_exact_mut(stride)
                            .enumerate()
                            .try_for_each(|(k, row)| f(model, &mut ws, first + k, row))
                    })
            })
        } else {
            pool.with(model, |ws| {
                out.chunks_mut(stride.max(1))
                    .enumerate()
                    .try_for_each(|(i, row)| f(model, ws, i, row))
            })
        }
    })
}

/// Fills `out` (rows of `stride` values) with `f(row, out_row)` for solves that own their
/// scratch (IK: one solve costs tens of µs, so rayon splits from `parallel_from` rows, one
/// row per task at least); GIL released. As in [`run`], each row is computed by exactly the
/// code of a single call.
pub fn run_solves<F>(
    py: Python<'_>,
    out: &mut [f64],
    stride: usize,
    parallel_from: usize,
    f: F,
) -> limbkin_core::Result<()>
where
    F: Fn(usize, &mut [f64]) -> limbkin_core::Result<()> + Sync,
{
    if stride == 0 {
        return Ok(());
    }
    let rows = out.len() / stride;
    py.detach(|| {
        let parallel = if rows < parallel_from.max(2) {
            None
        } else {
            thread_pool()
        };
        match parallel {
            Some(threads) => threads.install(|| {
                out.par_chunks_mut(stride)
                    .enumerate()
                    .try_for_each(|(i, row)| f(i, row))
            }),
            None => out
                .chunks_mut(stride)
                .enumerate()
                .try_for_each(|(i, row)| f(i, row)),
        }
    })
}

/// [`run`] for an algorithm with two outputs per row (e.g. a pose and a Jacobian): `f`
/// gets the row's slice of each; the same threading, workspaces and bit-identical rows.
#[allow(clippy::too_many_arguments)]
pub fn run2<F>(
    py: Python<'_>,
    model: &Model<f64>,
    pool: &WorkspacePool,
    rows: usize,
    (out_a, stride_a): (&mut [f64], usize),
    (out_b, stride_b): (&mut [f64], usize),
    f: F,
) -> limbkin_core::Result<()>
where
    F: Fn(
            &Model<f64>,
            &mut Workspace<f64>,
            usize,
            &mut [f64],
            &mut [f64],
        ) -> limbkin_core::Result<()>
        + Sync,
{
    debug_assert!(out_a.len() == rows * stride_a && out_b.len() == rows * stride_b);
    if rows == 0 || stride_a == 0 || stride_b == 0 {
        return Ok(());
    }
    let serial = |ws: &mut Workspace<f64>, first: usize, a: &mut [f64], b: &mut [f64]| {
        a.chunks_exact_mut(stride_a)
            .zip(b.chunks_exact_mut(stride_b))
            .enumerate()
            .try_for_each(|(k, (ra, rb))| f(model, ws, first + k, ra, rb))
    };
    if rows == 1 {
        return pool.with(model, |ws| serial(ws, 0, out_a, out_b));
    }
    py.detach(
        || match (rows >= PARALLEL_THRESHOLD).then(thread_pool).flatten() {
            Some(threads) => {
                let tasks = threads.current_num_threads() * TASKS_PER_THREAD;
                let per_task = rows.div_ceil(tasks).max(MIN_ROWS_PER_TASK);
                threads.install(|| {
                    out_a
                        .par_chunks_mut(stride_a * per_task)
                        .zip(out_b.par_chunks_mut(stride_b * per_task))
                        .enumerate()
                        .try_for_each(|(task, (a, b))| {
                            serial(&mut Workspace::new(model), task * per_task, a, b)
                        })
                })
            }
            None => pool.with(model, |ws| serial(ws, 0, out_a, out_b)),
        },
    )
}
