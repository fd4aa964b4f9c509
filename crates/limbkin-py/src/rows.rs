//! Batched methods whose per-state inputs have widths of their own (a task twist (m,), a
//! wrench (6,), a direction (3,)) beside `q`, or whose output shape depends on an option
//! (the task's rows): the batch rule, the input checks and the rows, on top of
//! [`crate::batch::run`] (GIL released for a batch, rayon above its threshold, each row
//! computed by exactly the code of a single call). The methods of `methods.rs` take inputs
//! of `q`'s shape only; these are written in `analysis.rs` and `control.rs` with this.
//!
//! The batch rule: `q` is (dof,) or (B, dof), each other input (width,) or (B, width); one
//! that is not batched is used for every row (a single configuration with a batch of
//! twists, or one wrench for a batch of configurations), two batches must have the same B.
//! The result has the leading B when any input is batched.

use crate::batch::run;
use crate::convert::{batched_shape, output, vectors, writable, Input};
use crate::declare::Array;
use crate::robot::Robot;
use limbkin_core::{Model, Workspace};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

/// A per-state input beside `q`: its value (an optional input absent or None: its rows
/// are empty slices; a required one None: a `TypeError` naming it), its name in messages,
/// its width, and whether it is required.
pub(crate) type Extra<'a, 'py> = (Option<&'a Bound<'py, PyAny>>, &'static str, usize, bool);

/// The checked inputs of a batched call: `q`, the others, and the batch.
pub(crate) struct Rows<'py, const N: usize> {
    q: Input<'py>,
    extras: [Option<Input<'py>>; N],
    /// `Some(B)` when any input is batched.
    pub batch: Option<usize>,
}

impl<'py, const N: usize> Rows<'py, N> {
    /// Checks `q` (dof,) or (B, dof) and each present input (width,) or (B, width), in
    /// argument order, and the batch rule.
    pub(crate) fn new(
        q: &Bound<'py, PyAny>,
        dof: usize,
        extras: [Extra<'_, 'py>; N],
    ) -> PyResult<Self> {
        let q = vectors(q, "q", dof)?;
        let mut batch = q.batch.map(|b| (b, "q"));
        let mut checked: [Option<Input<'py>>; N] = std::array::from_fn(|_| None);
        for (slot, (value, name, width, required)) in checked.iter_mut().zip(extras) {
            let Some(value) = value.filter(|v| !v.is_none()) else {
                if required {
                    return Err(PyTypeError::new_err(format!(
                        "{name}: expected an array of shape ({width},) or (B, {width}), got None"
                    )));
                }
                continue;
            };
            let input = vectors(value, name, width)?;
            match (batch, input.batch) {
                (Some((b, like)), Some(own)) if b != own => {
                    return Err(PyValueError::new_err(format!(
                        "{name}: expected shape ({width},) or ({b}, {width}) like {like}, got ({own}, {width})"
                    )))
                }
                (None, Some(own)) => batch = Some((own, name)),
                _ => {}
            }
            *slot = Some(input);
        }
        Ok(Self {
            q,
            extras: checked,
            batch: batch.map(|(b, _)| b),
        })
    }

    /// Number of rows (1 without a batch).
    pub(crate) fn len(&self) -> usize {
        self.batch.unwrap_or(1)
    }

    /// Row `i` of `q` and of each input (empty for an absent one).
    pub(crate) fn row(&self, i: usize) -> (&[f64], [&[f64]; N]) {
        fn at<'a>(input: &'a Input<'_>, i: usize) -> &'a [f64] {
            let data = input.data();
            match input.batch {
                Some(b) if b > 0 => {
                    let w = data.len() / b;
                    &data[i * w..(i + 1) * w]
                }
                Some(_) => &[],
                None => data,
            }
        }
        (
            at(&self.q, i),
            std::array::from_fn(|k| self.extras[k].as_ref().map_or(&[][..], |x| at(x, i))),
        )
    }
}

impl Robot {
    /// Runs `f(model, ws, q_row, input_rows, out_row)` over the rows of `q` and `extras` into
    /// a new array of per-row shape `item` (the leading B for a batch).
    pub(crate) fn rows_with<'py, const N: usize, F>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        extras: [Extra<'_, 'py>; N],
        item: &[usize],
        f: F,
    ) -> PyResult<Array<'py>>
    where
        F: Fn(
                &Model<f64>,
                &mut Workspace<f64>,
                &[f64],
                [&[f64]; N],
                &mut [f64],
            ) -> limbkin_core::Result<()>
            + Sync,
    {
        let rows = Rows::new(q, self.model.dof(), extras)?;
        let result = output(py, None, &batched_shape(rows.batch, item))?;
        {
            let mut w = writable(&result)?;
            self.run_rows(py, &rows, w.as_slice_mut()?, item.iter().product(), f)?;
        }
        Ok(result)
    }

    /// As [`rows_with`](Self::rows_with), into `out` (rows of `stride` values).
    pub(crate) fn run_rows<const N: usize, F>(
        &self,
        py: Python<'_>,
        rows: &Rows<'_, N>,
        out: &mut [f64],
        stride: usize,
        f: F,
    ) -> PyResult<()>
    where
        F: Fn(
                &Model<f64>,
                &mut Workspace<f64>,
                &[f64],
                [&[f64]; N],
                &mut [f64],
            ) -> limbkin_core::Result<()>
            + Sync,
    {
        // the rows as plain slices: what the (GIL-free) workers may see
        let q_rows: Vec<(&[f64], [&[f64]; N])> = (0..rows.len()).map(|i| rows.row(i)).collect();
        run(
            py,
            &self.model,
            &self.pool,
            q_rows.len(),
            out,
            stride,
            |model, ws, i, out_row| {
                let (q, extras) = q_rows[i];
                f(model, ws, q, extras, out_row)
            },
        )
    }
}
