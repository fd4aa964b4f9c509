//! [`Task`]: which rows of the 6 × n Jacobian `[v; ω]` a task uses.
//!
//! For the lecture's planar 2R arm the task (x, y, α) is rows `[0, 1, 5]`: the tip's
//! velocity in the plane and its rate of turn about `z`.

use crate::error::{Error, Result};
use crate::storage::JacobianBuf;
use crate::Real;

/// Rows of the 6 × n Jacobian (`0..3` linear velocity, `3..6` angular velocity).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Task {
    rows: [u8; 6],
    len: u8,
}

impl Task {
    /// All six rows.
    pub const FULL: Task = Task {
        rows: [0, 1, 2, 3, 4, 5],
        len: 6,
    };
    /// The linear velocity (rows 0, 1, 2).
    pub const LINEAR: Task = Task {
        rows: [0, 1, 2, 0, 0, 0],
        len: 3,
    };
    /// The angular velocity (rows 3, 4, 5).
    pub const ANGULAR: Task = Task {
        rows: [3, 4, 5, 0, 0, 0],
        len: 3,
    };

    /// A selection of distinct rows in `0..6`, in the order given.
    ///
    /// # Example
    /// ```
    /// use limbkin_core::analysis::task::Task;
    /// let planar = Task::from_rows(&[0, 1, 5]).unwrap(); // (x, y, α)
    /// assert_eq!(planar.rows(), &[0, 1, 5]);
    /// assert!(Task::from_rows(&[0, 0]).is_err() && Task::from_rows(&[6]).is_err());
    /// ```
    pub fn from_rows(rows: &[usize]) -> Result<Task> {
        const BAD: Error = Error::InvalidArgument {
            argument: "task",
            requirement: "1 to 6 distinct row indices in 0..6",
        };
        if rows.is_empty() || rows.len() > 6 {
            return Err(BAD);
        }
        let mut out = [0u8; 6];
        for (k, &r) in rows.iter().enumerate() {
            if r >= 6 || rows[..k].contains(&r) {
                return Err(BAD);
            }
            out[k] = r as u8;
        }
        Ok(Task {
            rows: out,
            len: rows.len() as u8,
        })
    }

    /// The rows, in order.
    pub fn rows(&self) -> &[u8] {
        &self.rows[..self.len as usize]
    }

    /// The task dimension `m` (number of rows).
    pub fn dim(&self) -> usize {
        self.len as usize
    }

    /// True when the task uses only linear rows (a position task).
    pub fn is_linear_only(&self) -> bool {
        self.rows().iter().all(|&r| r < 3)
    }

    /// Copies the task rows of `j` (6 × n) into the first `m` rows of `out` (6 × n).
    pub(crate) fn select<T: Real, J: JacobianBuf<T>, O: JacobianBuf<T>>(&self, j: &J, out: &mut O) {
        let n = j.view().ncols();
        for (k, &r) in self.rows().iter().enumerate() {
            for c in 0..n {
                out[(k, c)] = j[(r as usize, c)];
            }
        }
    }

    /// The task rows of a 6-vector.
    pub fn pick<T: Real>(&self, x: &nalgebra::Vector6<T>) -> nalgebra::Vector6<T> {
        let mut out = nalgebra::Vector6::zeros();
        for (k, &r) in self.rows().iter().enumerate() {
            out[k] = x[r as usize];
        }
        out
    }
}
