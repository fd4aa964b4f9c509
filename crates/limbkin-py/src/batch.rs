//! Running one algorithm over a batch of states: GIL released, rayon above a threshold,
//! each row computed by exactly the code of a single call (so results are bit-identical).

use crate::errors::to_py_err;
use crate::progress::Progress;
use limbkin_core::{Error, Model, Workspace};
use pyo3::prelude::*;
use rayon::prelude::*;
use std::ops::Range;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::Duration;

/// From this many rows a batch runs interruptibly ([`interruptible`]): at ~0.1–1 µs a row,
/// smaller batches end before a Ctrl-C could matter, and skip the watcher thread.
const INTERRUPTIBLE_FROM: usize = 16_384;
/// How often a waiting interruptible call looks for a pending signal (Ctrl-C).
const SIGNAL_POLL: Duration = Duration::from_millis(20);

/// The error a row returns once the call is cancelled (never seen by users: the call
/// returns the signal's exception instead).
fn cancelled() -> Error {
    Error::InvalidArgument {
        argument: "the call",
        requirement: "not interrupted",
    }
}

/// Runs `work` with the GIL released on a worker thread while the calling thread waits,
/// looking for pending signals every [`SIGNAL_POLL`]. On one (Ctrl-C: `KeyboardInterrupt`,
/// or whatever the signal handler raises) it sets the flag `work` polls (each row checks
/// it first), waits for the worker to stop and returns that exception: nothing partial is
/// returned. Without a signal, the result of `work`, with no added latency (the worker
/// wakes the waiting thread when done).
pub fn interruptible<R: Send>(
    py: Python<'_>,
    work: impl FnOnce(&AtomicBool) -> limbkin_core::Result<R> + Send,
) -> PyResult<R> {
    interruptible_ticking(py, &|_| Ok(()), work)
}

/// [`interruptible`], calling `tick` (GIL held) every poll period while the worker runs:
/// a progress bar moves from there. An error from `tick` cancels the work like a signal.
pub fn interruptible_ticking<R: Send>(
    py: Python<'_>,
    tick: &dyn Fn(Python<'_>) -> PyResult<()>,
    work: impl FnOnce(&AtomicBool) -> limbkin_core::Result<R> + Send,
) -> PyResult<R> {
    let cancel = AtomicBool::new(false);
    let finished = (Mutex::new(false), Condvar::new());
    std::thread::scope(|s| {
        let (cancel, finished) = (&cancel, &finished);
        let worker = s.spawn(move || {
            let r = work(cancel);
            if let Ok(mut done) = finished.0.lock() {
                *done = true;
            }
            finished.1.notify_all();
            r
        });
        // wait for the worker, a poll period at a time (GIL released), looking for signals
        let wait = || -> bool {
            let Ok(done) = finished.0.lock() else {
                return true;
            };
            match finished
                .1
                .wait_timeout_while(done, SIGNAL_POLL, |done| !*done)
            {
                Ok((done, _)) => *done,
                Err(_) => true,
            }
        };
        while !py.detach(wait) {
            if let Err(signal) = py.check_signals().and_then(|()| tick(py)) {
                cancel.store(true, Ordering::Relaxed);
                let _ = py.detach(|| worker.join());
                return Err(signal);
            }
        }
        match py.detach(|| worker.join()) {
            Ok(r) => r.map_err(to_py_err),
            Err(_) => Err(pyo3::exceptions::PyRuntimeError::new_err(
                "a limbkin worker thread panicked",
            )),
        }
    })
}

/// Whether `cancel` is set: the row returns [`cancelled`].
fn check(cancel: &AtomicBool) -> limbkin_core::Result<()> {
    if cancel.load(Ordering::Relaxed) {
        Err(cancelled())
    } else {
        Ok(())
    }
}

/// Below this many rows one thread does the work (spawning costs more than it saves).
const PARALLEL_THRESHOLD: usize = 256;
/// Rows per rayon task at least, so that a task amortizes its workspace.
const MIN_ROWS_PER_TASK: usize = 64;
/// Tasks per thread of a large batch: enough that a thread slowed by other work does not
/// hold up the call, few enough that workspaces and task hand-offs cost nothing per row.
const TASKS_PER_THREAD: usize = 4;

/// Where single calls and batch tasks get their workspace: this thread's, kept between
/// calls ([`crate::scratch::with_workspace`]). A unit type, so that every call site names
/// the robot's pool as before; it keeps no state per robot.
#[derive(Default)]
pub struct WorkspacePool;

impl WorkspacePool {
    /// Runs `f` with this thread's kept workspace for `model` (made on first use).
    #[inline]
    pub fn with<R>(&self, model: &Model<f64>, f: impl FnOnce(&mut Workspace<f64>) -> R) -> R {
        crate::scratch::with_workspace(model, f)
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

/// Fills `out` (rows of `stride` values) with `f(model, ws, row, out_row)` for `rows` rows;
/// from [`INTERRUPTIBLE_FROM`] rows, interruptible by Ctrl-C. [`run_blocks`], a row at a time.
pub fn run<F>(
    py: Python<'_>,
    model: &Model<f64>,
    pool: &WorkspacePool,
    rows: usize,
    out: &mut [f64],
    stride: usize,
    f: F,
) -> PyResult<()>
where
    F: Fn(&Model<f64>, &mut Workspace<f64>, usize, &mut [f64]) -> limbkin_core::Result<()> + Sync,
{
    run_blocks(
        py,
        model,
        pool,
        rows,
        out,
        stride,
        |model, ws, mut range, block| {
            let first = range.start;
            range.try_for_each(|i| {
                let k = i - first;
                f(model, ws, i, &mut block[k * stride..(k + 1) * stride])
            })
        },
    )
}

/// Fills `out` (rows of `stride` values) block by block: `f(model, ws, rows, block)`
/// writes the rows `rows` into `block` (up to [`BLOCK_ROWS`] of them: a kernel
/// that runs several states at once gets them together, and a Ctrl-C is seen between
/// blocks). GIL released; rayon above [`PARALLEL_THRESHOLD`] rows, a few tasks per thread,
/// each with one workspace; interruptible from [`INTERRUPTIBLE_FROM`] rows. `f` must give
/// each row the bits of a single call.
pub fn run_blocks<F>(
    py: Python<'_>,
    model: &Model<f64>,
    pool: &WorkspacePool,
    rows: usize,
    out: &mut [f64],
    stride: usize,
    f: F,
) -> PyResult<()>
where
    F: Fn(&Model<f64>, &mut Workspace<f64>, Range<usize>, &mut [f64]) -> limbkin_core::Result<()>
        + Sync,
{
    debug_assert_eq!(out.len(), rows * stride);
    if rows <= 1 || stride == 0 {
        // one row, or rows of nothing to write (their checks still run, as single calls')
        return pool
            .with(model, |ws| f(model, ws, 0..rows, out))
            .map_err(to_py_err);
    }
    let serial = |cancel: &AtomicBool, ws: &mut Workspace<f64>, first: usize, part: &mut [f64]| {
        part.chunks_mut(stride * BLOCK_ROWS)
            .enumerate()
            .try_for_each(|(k, block)| {
                check(cancel)?;
                let start = first + k * BLOCK_ROWS;
                f(model, ws, start..start + block.len() / stride, block)
            })
    };
    let mut work =
        |cancel: &AtomicBool| match (rows >= PARALLEL_THRESHOLD).then(thread_pool).flatten() {
            Some(threads) => {
                // a few tasks per thread (load balance on a shared machine), each with one
                // workspace for all its rows
                let tasks = threads.current_num_threads() * TASKS_PER_THREAD;
                let per_task = rows.div_ceil(tasks).max(MIN_ROWS_PER_TASK);
                threads.install(|| {
                    out.par_chunks_mut(stride * per_task)
                        .enumerate()
                        .try_for_each(|(task, part)| {
                            crate::scratch::with_workspace(model, |ws| {
                                serial(cancel, ws, task * per_task, part)
                            })
                        })
                })
            }
            None => pool.with(model, |ws| serial(cancel, ws, 0, out)),
        };
    if rows >= INTERRUPTIBLE_FROM {
        interruptible(py, work)
    } else {
        py.detach(move || work(&AtomicBool::new(false)))
            .map_err(to_py_err)
    }
}

/// Fills `out` (rows of `stride` values) with `f(row, out_row)` for solves that own their
/// scratch (IK: one solve costs tens of µs, so rayon splits from `parallel_from` rows, one
/// row per task at least); GIL released, interruptible by Ctrl-C from `parallel_from`
/// rows. As in [`run`], each row is computed by exactly the code of a single call.
pub fn run_solves<F>(
    py: Python<'_>,
    out: &mut [f64],
    stride: usize,
    parallel_from: usize,
    progress: &Progress,
    f: F,
) -> PyResult<()>
where
    F: Fn(usize, &mut [f64]) -> limbkin_core::Result<()> + Sync,
{
    if stride == 0 {
        return Ok(());
    }
    let rows = out.len() / stride;
    let mut work = |cancel: &AtomicBool| {
        let parallel = if rows < parallel_from.max(2) {
            None
        } else {
            thread_pool()
        };
        let row = |i: usize, out_row: &mut [f64]| {
            check(cancel)?;
            f(i, out_row)?;
            if progress.active() {
                progress.add(1);
            }
            Ok(())
        };
        match parallel {
            Some(threads) => threads.install(|| {
                out.par_chunks_mut(stride)
                    .enumerate()
                    .try_for_each(|(i, r)| row(i, r))
            }),
            None => out
                .chunks_mut(stride)
                .enumerate()
                .try_for_each(|(i, r)| row(i, r)),
        }
    };
    if rows >= parallel_from.max(2) || progress.active() {
        let r = interruptible_ticking(py, &|py| progress.tick(py), work);
        progress.finish(py, r.is_ok())?;
        r
    } else {
        py.detach(move || work(&AtomicBool::new(false)))
            .map_err(to_py_err)
    }
}

/// Rows per block of [`run2`]: a kernel that runs several states at once gets them
/// together, and a Ctrl-C is seen between blocks (256 rows: well under a millisecond).
const BLOCK_ROWS: usize = 256;

/// [`run`] for an algorithm with two outputs per row (a pose and a Jacobian) whose kernel
/// takes several rows at once: `f(model, ws, first, a, b)` fills the rows `first..` that
/// the blocks `a` (rows of `stride_a`) and `b` (rows of `stride_b`) hold, up to
/// [`BLOCK_ROWS`] at a time. The same threading, workspaces and interruption as [`run`];
/// the kernel must give each row the bits of a single call (it does:
/// `limbkin_core::algo::kinematics_batch`, tested bit for bit).
#[allow(clippy::too_many_arguments)]
pub fn run2<F>(
    py: Python<'_>,
    model: &Model<f64>,
    pool: &WorkspacePool,
    rows: usize,
    (out_a, stride_a): (&mut [f64], usize),
    (out_b, stride_b): (&mut [f64], usize),
    f: F,
) -> PyResult<()>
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
    let serial = |cancel: &AtomicBool,
                  ws: &mut Workspace<f64>,
                  first: usize,
                  a: &mut [f64],
                  b: &mut [f64]| {
        a.chunks_mut(stride_a * BLOCK_ROWS)
            .zip(b.chunks_mut(stride_b * BLOCK_ROWS))
            .enumerate()
            .try_for_each(|(k, (ra, rb))| {
                check(cancel)?;
                f(model, ws, first + k * BLOCK_ROWS, ra, rb)
            })
    };
    if rows == 1 {
        let never = AtomicBool::new(false);
        return pool
            .with(model, |ws| serial(&never, ws, 0, out_a, out_b))
            .map_err(to_py_err);
    }
    let mut work =
        |cancel: &AtomicBool| match (rows >= PARALLEL_THRESHOLD).then(thread_pool).flatten() {
            Some(threads) => {
                let tasks = threads.current_num_threads() * TASKS_PER_THREAD;
                let per_task = rows.div_ceil(tasks).max(MIN_ROWS_PER_TASK);
                threads.install(|| {
                    out_a
                        .par_chunks_mut(stride_a * per_task)
                        .zip(out_b.par_chunks_mut(stride_b * per_task))
                        .enumerate()
                        .try_for_each(|(task, (a, b))| {
                            crate::scratch::with_workspace(model, |ws| {
                                serial(cancel, ws, task * per_task, a, b)
                            })
                        })
                })
            }
            None => pool.with(model, |ws| serial(cancel, ws, 0, out_a, out_b)),
        };
    if rows >= INTERRUPTIBLE_FROM {
        interruptible(py, work)
    } else {
        py.detach(move || work(&AtomicBool::new(false)))
            .map_err(to_py_err)
    }
}
