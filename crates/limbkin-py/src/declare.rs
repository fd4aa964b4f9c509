//! One declaration per batched method: the [`batched_methods!`] macro and the pieces its
//! expansion calls.
//!
//! A batched method takes `q` and further per-state inputs of `q`'s shape ((dof,) or
//! (B, dof)), maybe the external wrenches `f_ext`, maybe keyword options, and `out=`. Its
//! declaration (in `methods.rs`) names those, the per-state output shape and the core call;
//! everything else comes from here, the same for every method:
//!
//! - the `#[pymethods]` function with its pyo3 signature, in the order
//!   `(q, inputs…, [f_ext=None, f_ext_reference="local",] options…, [out=None])`, and the
//!   docstring of the declaration;
//! - the checks, in this order: `f_ext` (its reference, then the dict), the options in
//!   declaration order (unknown frame, bad reference … before any row is computed), then
//!   [`Robot::per_row`]: `q`, the other inputs (each of `q`'s shape), the wrenches' batch,
//!   `out`;
//! - the rows: one with a pooled workspace for a single state, the GIL released for a
//!   batch and rayon above a threshold ([`crate::batch::run`]), each row computed by exactly
//!   the code of a single call;
//! - the result written into the row by [`RowValue`], core errors mapped once
//!   ([`crate::errors`]);
//! - an entry of the table `limbkin._limbkin.BATCHED_METHODS` (name, inputs, `f_ext`,
//!   options and their defaults, shape, `out`), from which `python/tests/test_api.py`
//!   drives its generic shape / batch / `out=` / NaN / wrong-shape tests.
//!
//! The grammar of one declaration (doc comments first; their first line is the Python
//! signature, as for every method of the class):
//!
//! ```text
//! /// name(q, qd, …, out=None) -> (dof,) or (B, dof)
//! fn name(q, qd, … ; f_ext, option: Type = default, …) -> [dims] = |model, ws| call;
//! ```
//!
//! for example
//!
//! ```text
//! /// jacobian(q, frame=None, reference="local_world_aligned", out=None) -> (6, dof) …
//! fn jacobian(q; frame: FrameId = None, reference: Reference = "local_world_aligned")
//!     -> [6, dof] = |m, ws| frame_jacobian(m, ws, q, frame, reference);
//! ```
//!
//! - inputs: identifiers, `q` first; in the call each is its row (`&[f64]`, length dof).
//! - after `;` (all optional): `f_ext` first, the row's `&[ExternalWrench]` in the call;
//!   then options. `name: Type = None` takes `Option<&str>` from Python, `name: Type =
//!   "text"` takes `&str`; `Type: ParseOption<_>` makes the value the call sees ([`FrameId`]:
//!   a frame name, None the tool frame; [`Reference`]; `MinvMethod`).
//! - dims: `dof`, `dof + k` or a number, e.g. `[dof + 1, 4, 4]`. `-> float` instead: one
//!   number per state, a Python float for a single state, no `out=`.
//! - the call returns `limbkin_core::Result<V>`, `V:` [`RowValue`] (vectors, matrices,
//!   Jacobians, poses, numbers); `|model, ws, out|` gives it the row (`&mut [f64]`) to
//!   write itself, and it returns `()`.
//! - optionally, after the call, `, rows |model, ws, out| call`: a kernel that computes
//!   several states at once (a batch without wrenches goes there, up to 256 rows at a
//!   time): each input is then the states one after the other, `out` their output rows
//!   (every entry to be written), and the call returns `limbkin_core::Result<()>`. Each row
//!   must have the bits of the single call (`test_api.py` checks every batched method).
//!
//! How it expands: a `macro_rules!` reading the declarations one at a time (each step
//! appends a finished function and table entry), so that all of them land in one
//! `#[pymethods] impl Robot` block and one const table. The names a call uses (inputs,
//! `f_ext`, options, `model, ws, out`) are the declaration's own tokens: hygiene lets the
//! call see those and nothing else of the expansion. A malformed declaration is a
//! `compile_error!` saying what was expected.

use crate::batch::run_blocks;
use crate::convert::{
    batched_shape, check_finite, output, overlaps, plain_output, plain_vector, uninit_output,
    vectors, vectors_like, writable,
};
use crate::errors::IntoPy;
use crate::robot::{reference, Robot, Wrenches};
use limbkin_core::algo::external::ExternalWrench;
use limbkin_core::{FrameId, Model, Motion, Reference, Workspace, SE3};
use nalgebra::{DMatrix, DVector, Matrix6xX};
use numpy::{PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

/// Expands declarations of batched `Robot` methods (grammar in the module doc) into one
/// `#[pymethods]` block and the table `BATCHED_METHODS` of their [`BatchedMethod`]s.
macro_rules! batched_methods {
    // ---- all declarations expanded: one #[pymethods] block and the table
    (@next [$($methods:tt)*] [$($table:tt)*]) => {
        #[::pyo3::pymethods]
        impl $crate::robot::Robot {
            $($methods)*
        }

        /// Every method declared here, in declaration order (`_limbkin.BATCHED_METHODS`).
        pub(crate) const BATCHED_METHODS: &[$crate::declare::BatchedMethod] = &[$($table)*];
    };

    // ---- one declaration: an array per state, `out=`
    (@next $methods:tt $table:tt
        $(#[doc = $doc:literal])*
        fn $name:ident($q:ident $(, $x:ident)* $(; $($options:tt)*)?) -> [$($dim:tt)*]
            = |$m:pat_param, $ws:pat_param $(, $out:ident)?| $call:expr
            $(, rows |$bm:pat_param, $bws:pat_param, $bout:ident| $bcall:expr)?;
        $($rest:tt)*
    ) => {
        $crate::declare::batched_methods!(@options
            [[$($doc)*] $name [$q $(, $x)*] [out] [$($dim)*] [Array array]
             [$m, $ws $(, $out)?] [$call] [$([$bm, $bws, $bout] $bcall)?]]
            [] [] [$($($options)*)?] $methods $table [$($rest)*]
        );
    };

    // ---- one declaration: a number per state (a float for one state), no `out=`
    (@next $methods:tt $table:tt
        $(#[doc = $doc:literal])*
        fn $name:ident($q:ident $(, $x:ident)* $(; $($options:tt)*)?) -> float
            = |$m:pat_param, $ws:pat_param $(, $out:ident)?| $call:expr;
        $($rest:tt)*
    ) => {
        $crate::declare::batched_methods!(@options
            [[$($doc)*] $name [$q $(, $x)*] [] [] [FloatOrArray float_or_array]
             [$m, $ws $(, $out)?] [$call] []]
            [] [] [$($($options)*)?] $methods $table [$($rest)*]
        );
    };

    // ---- anything else in place of a declaration
    (@next $methods:tt $table:tt $($bad:tt)+) => {
        compile_error!(concat!(
            "batched_methods!: expected `/// doc` and `fn name(q, … [; f_ext] [; option: Type = ",
            "default, …]) -> [dims] (or float) = |model, ws [, out]| call;`, got `",
            stringify!($($bad)+), "`"
        ));
    };

    // ---- the options, one at a time: `f_ext` (first only), then `name: Type = default`
    (@options $decl:tt [] [] [$fx:ident $(, $($more:tt)*)?] $($tail:tt)*) => {
        $crate::declare::batched_methods!(@is_f_ext $fx);
        $crate::declare::batched_methods!(@options
            $decl [$fx f_ext_reference] [] [$($($more)*)?] $($tail)*
        );
    };
    (@options $decl:tt $fx:tt [$($opts:tt)*]
        [$opt:ident: $ty:ty = None $(, $($more:tt)*)?] $($tail:tt)*
    ) => {
        $crate::declare::batched_methods!(@options
            $decl $fx [$($opts)* ($opt: Option<&::pyo3::Bound<'py, ::pyo3::PyAny>> = None => $ty)]
            [$($($more)*)?] $($tail)*
        );
    };
    (@options $decl:tt $fx:tt [$($opts:tt)*]
        [$opt:ident: $ty:ty = $default:tt $(, $($more:tt)*)?] $($tail:tt)*
    ) => {
        $crate::declare::batched_methods!(@options
            $decl $fx [$($opts)* ($opt: &str = $default => $ty)] [$($($more)*)?] $($tail)*
        );
    };
    (@options [$($decl:tt)*] $fx:tt $opts:tt [] $($tail:tt)*) => {
        $crate::declare::batched_methods!(@method $($decl)* $fx $opts $($tail)*);
    };
    (@options $decl:tt $fx:tt $opts:tt [$($bad:tt)*] $($tail:tt)*) => {
        compile_error!(concat!(
            "batched_methods!: expected `f_ext` (first) or options `name: Type = default`, got `",
            stringify!($($bad)*), "`"
        ));
    };

    // ---- one method, every part known: append its function and its table entry
    (@method [$($doc:literal)*] $name:ident [$q:ident $(, $x:ident)*] [$($outp:ident)?]
        [$($dim:tt)*] [$ret:ident $finish:ident] [$m:pat_param, $ws:pat_param $(, $out:ident)?]
        [$call:expr] [$($rows:tt)*] [$($fx:ident $fref:ident)?]
        [$(($opt:ident: $pyty:ty = $default:tt => $ty:ty))*]
        [$($methods:tt)*] [$($table:tt)*] [$($rest:tt)*]
    ) => {
        $crate::declare::batched_methods!(@next
            [
                $($methods)*

                $(#[doc = $doc])*
                #[pyo3(signature = (
                    $q, $($x,)* $($fx=None, $fref="local",)? $($opt=$default,)* $($outp=None)?
                ))]
                fn $name<'py>(
                    &self,
                    py: ::pyo3::Python<'py>,
                    $q: &::pyo3::Bound<'py, ::pyo3::PyAny>,
                    $($x: &::pyo3::Bound<'py, ::pyo3::PyAny>,)*
                    $($fx: Option<&::pyo3::Bound<'py, ::pyo3::PyAny>>, $fref: &str,)?
                    $($opt: $pyty,)*
                    $($outp: Option<&::pyo3::Bound<'py, ::pyo3::PyAny>>,)?
                ) -> ::pyo3::PyResult<$crate::declare::$ret<'py>> {
                    let wrenches =
                        $crate::declare::batched_methods!(@wrenches self $(, $fx, $fref)?);
                    $(let $opt: $ty = $crate::declare::ParseOption::parse(self, $opt)?;)*
                    let item = $crate::declare::Dim::eval_all(
                        $crate::declare::batched_methods!(@dims [] $($dim)*),
                        self.model.dof(),
                    );
                    let result = self.per_row(
                        py,
                        $q,
                        [$(($x, stringify!($x))),*],
                        wrenches.as_ref(),
                        &item,
                        $crate::declare::batched_methods!(@or_none $($outp)?),
                        |$m, $ws, row, out_row| {
                            let $q = row.q;
                            let [$($x),*] = row.extras;
                            $(let $fx = row.f_ext;)?
                            // a call that writes its row itself starts from zeros
                            // (the output may be uninitialized: `uninit_output`)
                            $(let $out = { out_row.fill(0.0); &mut *out_row };)?
                            $crate::declare::RowValue::write($call?, out_row);
                            Ok(())
                        },
                        $crate::declare::batched_methods!(@rows [$q $(, $x)*] $($rows)*),
                    )?;
                    $crate::declare::$finish(result)
                }
            ]
            [
                $($table)*
                $crate::declare::BatchedMethod {
                    name: stringify!($name),
                    inputs: &[stringify!($q) $(, stringify!($x))*],
                    f_ext: $crate::declare::batched_methods!(@present $($fx)?),
                    options: &[$((
                        stringify!($opt),
                        $crate::declare::batched_methods!(@default $default),
                    )),*],
                    shape: &$crate::declare::batched_methods!(@dims [] $($dim)*),
                    out: $crate::declare::batched_methods!(@present $($outp)?),
                },
            ]
            $($rest)*
        );
    };

    // ---- small pieces
    (@is_f_ext f_ext) => {};
    (@is_f_ext $other:ident) => {
        compile_error!(concat!(
            "batched_methods!: `", stringify!($other), "`: the external wrenches are `f_ext`; ",
            "an option is `name: Type = default`"
        ));
    };
    (@wrenches $robot:ident) => { None };
    (@wrenches $robot:ident, $fx:ident, $fref:ident) => { $robot.wrenches($fx, $fref)? };
    (@rows [$q:ident $(, $x:ident)*]) => { None };
    (@rows [$q:ident $(, $x:ident)*] [$bm:pat_param, $bws:pat_param, $bout:ident] $bcall:expr) => {
        Some(&|$bm: &::limbkin_core::Model<f64>,
               $bws: &mut ::limbkin_core::Workspace<f64>,
               rows: &$crate::declare::Rows<'_, _>,
               $bout: &mut [f64]| {
            let $q = rows.q;
            let [$($x),*] = rows.extras;
            $bcall
        })
    };
    (@or_none) => { None };
    (@or_none $e:ident) => { $e };
    (@present) => { false };
    (@present $i:ident) => { true };
    (@default None) => { None };
    (@default $s:tt) => { Some($s) };
    (@dims [$($acc:expr),*]) => { [$($acc),*] };
    (@dims [$($acc:expr),*] dof + $k:literal $(, $($rest:tt)*)?) => {
        $crate::declare::batched_methods!(
            @dims [$($acc,)* $crate::declare::Dim::Dof($k)] $($($rest)*)?
        )
    };
    (@dims [$($acc:expr),*] dof $(, $($rest:tt)*)?) => {
        $crate::declare::batched_methods!(
            @dims [$($acc,)* $crate::declare::Dim::Dof(0)] $($($rest)*)?
        )
    };
    (@dims [$($acc:expr),*] $k:literal $(, $($rest:tt)*)?) => {
        $crate::declare::batched_methods!(
            @dims [$($acc,)* $crate::declare::Dim::Fixed($k)] $($($rest)*)?
        )
    };

    (@dims [$($acc:expr),*] $($bad:tt)+) => {
        compile_error!(concat!(
            "batched_methods!: a dimension is `dof`, `dof + k` or a number, got `",
            stringify!($($bad)+), "`"
        ))
    };

    // ---- entry (a declaration never starts with `@`: internal steps cannot end up here)
    ($($declarations:tt)*) => {
        $crate::declare::batched_methods!(@next [] [] $($declarations)*);
    };
}
pub(crate) use batched_methods;

/// One declared batched method, as data (a dict in `_limbkin.BATCHED_METHODS`).
pub(crate) struct BatchedMethod {
    /// Python name.
    pub name: &'static str,
    /// The per-state inputs, `q` first, each of shape (dof,) or (B, dof).
    pub inputs: &'static [&'static str],
    /// Takes `f_ext=None, f_ext_reference="local"`.
    pub f_ext: bool,
    /// Keyword options and their defaults (`None` or a string).
    pub options: &'static [(&'static str, Option<&'static str>)],
    /// Output shape of one state (a batch adds a leading axis); `[]`: a number.
    pub shape: &'static [Dim],
    /// Takes `out=`.
    pub out: bool,
}

/// One axis of a per-state output shape.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Dim {
    /// A fixed length.
    Fixed(usize),
    /// `dof + k`.
    Dof(usize),
}

impl Dim {
    /// The lengths for a model with `dof` joint variables.
    pub(crate) fn eval_all<const K: usize>(dims: [Dim; K], dof: usize) -> [usize; K] {
        dims.map(|d| match d {
            Dim::Fixed(n) => n,
            Dim::Dof(k) => dof + k,
        })
    }

    fn to_python<'py>(self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(match self {
            Dim::Fixed(n) => n.into_pyobject(py)?.into_any(),
            Dim::Dof(0) => "dof".into_pyobject(py)?.into_any(),
            Dim::Dof(k) => format!("dof+{k}").into_pyobject(py)?.into_any(),
        })
    }
}

/// The table as Python data: a tuple of dicts `{"name", "inputs", "f_ext", "options",
/// "shape", "out"}` (dims: an int, "dof" or "dof+k").
pub(crate) fn table<'py>(
    py: Python<'py>,
    methods: &[BatchedMethod],
) -> PyResult<Bound<'py, PyTuple>> {
    let entries = methods
        .iter()
        .map(|m| {
            let d = PyDict::new(py);
            d.set_item("name", m.name)?;
            d.set_item("inputs", PyTuple::new(py, m.inputs)?)?;
            d.set_item("f_ext", m.f_ext)?;
            let options = PyDict::new(py);
            for (name, default) in m.options {
                options.set_item(name, default)?;
            }
            d.set_item("options", options)?;
            let shape = m
                .shape
                .iter()
                .map(|dim| dim.to_python(py))
                .collect::<PyResult<Vec<_>>>()?;
            d.set_item("shape", PyTuple::new(py, shape)?)?;
            d.set_item("out", m.out)?;
            Ok(d)
        })
        .collect::<PyResult<Vec<_>>>()?;
    PyTuple::new(py, entries)
}

/// A keyword option of a batched method, turned from its Python value `A` into the value
/// the core call takes, once per call and before any row is computed.
pub(crate) trait ParseOption<A>: Sized {
    /// The option's value for `robot`, or the error naming the bad argument.
    fn parse(robot: &Robot, value: A) -> PyResult<Self>;
}

/// `frame=None`: a frame name (`KeyError` with close matches if unknown); None: the tool
/// frame; anything else a `TypeError` naming `frame`.
impl ParseOption<Option<&Bound<'_, PyAny>>> for FrameId {
    fn parse(robot: &Robot, value: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        match value.filter(|v| !v.is_none()) {
            None => robot.frame(None),
            Some(v) => {
                let name: String = v.extract().map_err(|_| {
                    let kind = v
                        .get_type()
                        .name()
                        .map(|n| n.to_string())
                        .unwrap_or_default();
                    pyo3::exceptions::PyTypeError::new_err(format!(
                        "frame: expected a frame name (str) or None, got {kind}"
                    ))
                })?;
                robot.frame(Some(&name))
            }
        }
    }
}

/// `reference="…"`: "local", "world" or "local_world_aligned".
impl ParseOption<&str> for Reference {
    fn parse(_: &Robot, value: &str) -> PyResult<Self> {
        reference(value)
    }
}

/// A core result written into the output row of one state (row-major, C order).
pub(crate) trait RowValue {
    /// Writes `self` into `row` (exactly the row's length).
    fn write(self, row: &mut [f64]);
}

/// The call wrote the row itself.
impl RowValue for () {
    fn write(self, _row: &mut [f64]) {}
}

/// One number (shape ()).
impl RowValue for f64 {
    fn write(self, row: &mut [f64]) {
        row[0] = self;
    }
}

/// A joint-space vector (dof,).
impl RowValue for &DVector<f64> {
    fn write(self, row: &mut [f64]) {
        row.copy_from_slice(self.as_slice());
    }
}

/// A joint-space matrix (dof, dof), e.g. the Coriolis matrix.
impl RowValue for &DMatrix<f64> {
    fn write(self, row: &mut [f64]) {
        write_row_major(self.as_slice(), self.nrows(), self.ncols(), row);
    }
}

/// A matrix that is exactly symmetric — both triangles written from the same numbers, as
/// `crba` writes M(q) and both `minv` algorithms M(q)⁻¹ — so its column-major storage is already its row-major layout: one
/// copy instead of a transposition (for M of 7 joints, ~10 ns a row).
pub(crate) struct Symmetric<'a>(pub &'a DMatrix<f64>);

impl RowValue for Symmetric<'_> {
    fn write(self, row: &mut [f64]) {
        debug_assert!(self.0 == &self.0.transpose(), "Symmetric: not symmetric");
        row.copy_from_slice(self.0.as_slice());
    }
}

/// A 6 × dof Jacobian.
impl RowValue for &Matrix6xX<f64> {
    fn write(self, row: &mut [f64]) {
        write_row_major(self.as_slice(), 6, self.ncols(), row);
    }
}

/// A twist `[v; ω]` (6,).
impl RowValue for Motion<f64> {
    fn write(self, row: &mut [f64]) {
        row.copy_from_slice(self.to_vector().as_slice());
    }
}

/// A pose (4, 4).
impl RowValue for SE3<f64> {
    fn write(self, row: &mut [f64]) {
        write_pose(&self, row);
    }
}

/// Poses one after another (n, 4, 4).
impl RowValue for &[SE3<f64>] {
    fn write(self, row: &mut [f64]) {
        for (pose, out) in self.iter().zip(row.chunks_exact_mut(16)) {
            write_pose(pose, out);
        }
    }
}

/// A column-major `rows × cols` matrix into `out`, row-major: column by column from the
/// contiguous storage (no index checks per entry against the matrix's dimensions).
pub(crate) fn write_row_major(col_major: &[f64], rows: usize, cols: usize, out: &mut [f64]) {
    let out = &mut out[..rows * cols];
    for (c, column) in col_major.chunks_exact(rows).enumerate() {
        for (r, &x) in column.iter().enumerate() {
            out[r * cols + c] = x;
        }
    }
}

/// A pose as a 4×4 homogeneous matrix, row-major.
pub(crate) fn write_pose(m: &SE3<f64>, out: &mut [f64]) {
    m.write_row_major(out);
}

/// What a method with an array per state returns.
pub(crate) type Array<'py> = Bound<'py, PyArrayDyn<f64>>;
/// What a method with a number per state returns: a float for one state, else an array.
pub(crate) type FloatOrArray<'py> = Bound<'py, PyAny>;

/// The result of a method with an array per state, as computed.
pub(crate) fn array(a: Array<'_>) -> PyResult<Array<'_>> {
    Ok(a)
}

/// A 0-d result becomes a Python float.
pub(crate) fn float_or_array(a: Array<'_>) -> PyResult<FloatOrArray<'_>> {
    if a.ndim() == 0 {
        a.call_method0("item")
    } else {
        Ok(a.into_any())
    }
}

/// One state row handed to a core call: `q`, the other inputs in declaration order, and the
/// external wrenches of this row.
pub(crate) struct Row<'a, const N: usize> {
    pub q: &'a [f64],
    pub extras: [&'a [f64]; N],
    pub f_ext: &'a [ExternalWrench<f64>],
}

/// Consecutive states of a batch for a rows kernel: `q` and each input of `q`'s shape, the
/// states one after the other (`dof` numbers each).
pub(crate) struct Rows<'a, const N: usize> {
    pub q: &'a [f64],
    pub extras: [&'a [f64]; N],
}

/// A kernel that computes several states at once (a declaration's `rows` clause): fills
/// the output rows of the [`Rows`] it is given, each with the bits of the single call.
pub(crate) type RowsKernel<'k, const N: usize> = dyn Fn(&Model<f64>, &mut Workspace<f64>, &Rows<'_, N>, &mut [f64]) -> limbkin_core::Result<()>
    + Sync
    + 'k;

impl Robot {
    /// Runs `f` on each row of `q` (and of the `extras`, which must have `q`'s shape) into an
    /// output of per-row shape `item`; `f_ext` rows go with the state rows. A batch without
    /// wrenches goes to `rows` instead, when the declaration has one, a block of rows at a
    /// time.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn per_row<'py, const N: usize, F>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        extras: [(&Bound<'py, PyAny>, &'static str); N],
        f_ext: Option<&Wrenches>,
        item: &[usize],
        out: Option<&Bound<'py, PyAny>>,
        f: F,
        rows: Option<&RowsKernel<'_, N>>,
    ) -> PyResult<Array<'py>>
    where
        F: Fn(
                &Model<f64>,
                &mut Workspace<f64>,
                &Row<'_, N>,
                &mut [f64],
            ) -> limbkin_core::Result<()>
            + Sync,
    {
        if let Some(result) = self.single_state(py, q, &extras, f_ext, item, out, &f)? {
            return Ok(result);
        }
        let dof = self.model.dof();
        let q = vectors(q, "q", dof)?;
        let extras: Vec<_> = extras
            .iter()
            .map(|(v, name)| vectors_like(v, name, dof, &q, "q"))
            .collect::<PyResult<_>>()?;
        let wrenches = match f_ext {
            Some(w) => w.rows(q.batch)?,
            None => Vec::new(),
        };
        let per_row_wrenches = f_ext.map_or(0, |w| w.len());
        let shape = batched_shape(q.batch, item);
        let result = match out {
            None => uninit_output(py, &shape),
            Some(_) => output(py, out, &shape)?,
        };
        {
            let mut w = writable(&result)?;
            let data = w.as_slice_mut()?;
            let stride: usize = item.iter().product();
            let qs = q.data();
            let xs: Vec<&[f64]> = extras.iter().map(|e| e.data()).collect();
            // the rows kernel serves calls without wrenches
            let rows = rows.filter(|_| per_row_wrenches == 0);
            run_blocks(
                py,
                &self.model,
                &self.pool,
                q.rows(),
                data,
                stride,
                |model, ws, mut range, block| {
                    let first = range.start;
                    if let Some(kernel) = rows {
                        let states = first * dof..range.end * dof;
                        let rows = Rows {
                            q: &qs[states.clone()],
                            extras: std::array::from_fn(|k| &xs[k][states.clone()]),
                        };
                        return kernel(model, ws, &rows, block);
                    }
                    range.try_for_each(|i| {
                        let state = i * dof..(i + 1) * dof;
                        let row = Row {
                            q: &qs[state.clone()],
                            extras: std::array::from_fn(|k| &xs[k][state.clone()]),
                            f_ext: &wrenches[i * per_row_wrenches..(i + 1) * per_row_wrenches],
                        };
                        let k = i - first;
                        f(model, ws, &row, &mut block[k * stride..(k + 1) * stride])
                    })
                },
            )?;
        }
        Ok(result)
    }

    /// The fast path of [`Robot::per_row`] for the common single call: every input a
    /// C-contiguous float64 array of shape (dof,), `out` absent or exactly right. Inputs
    /// are read without rust-numpy's borrow tracking (sound: the GIL stays held from here
    /// to the end of the computation, so no Python code runs meanwhile, and an `out` that
    /// shares memory with an input goes to the general path, which rejects it). `None`:
    /// not this case; the general path converts, checks and reports.
    #[allow(clippy::too_many_arguments)]
    #[allow(unsafe_code)] // untracked borrows of the inputs and of the output, as described
    fn single_state<'py, const N: usize, F>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        extras: &[(&Bound<'py, PyAny>, &'static str); N],
        f_ext: Option<&Wrenches>,
        item: &[usize],
        out: Option<&Bound<'py, PyAny>>,
        f: &F,
    ) -> PyResult<Option<Array<'py>>>
    where
        F: Fn(
            &Model<f64>,
            &mut Workspace<f64>,
            &Row<'_, N>,
            &mut [f64],
        ) -> limbkin_core::Result<()>,
    {
        let dof = self.model.dof();
        // SAFETY (all three blocks): see the doc comment; the slices live within this call.
        let Some(qs) = (unsafe { plain_vector(q, dof) }) else {
            return Ok(None);
        };
        let mut xs: [&[f64]; N] = [&[]; N];
        for (x, (obj, _)) in xs.iter_mut().zip(extras) {
            match unsafe { plain_vector(obj, dof) } {
                Some(s) => *x = s,
                None => return Ok(None),
            }
        }
        let result = match out {
            None => uninit_output(py, item),
            Some(o) => match plain_output(o, item) {
                Some(a) => a,
                None => return Ok(None),
            },
        };
        let data = unsafe { result.as_slice_mut() }
            .map_err(|e| pyo3::exceptions::PyValueError::new_err(format!("out: {e}")))?;
        if overlaps(data, qs) || xs.iter().any(|x| overlaps(data, x)) {
            return Ok(None);
        }
        check_finite("q", qs, dof)?;
        for (x, (_, name)) in xs.iter().zip(extras) {
            check_finite(name, x, dof)?;
        }
        let wrenches = match f_ext {
            Some(w) => w.rows(None)?,
            None => Vec::new(),
        };
        let row = Row {
            q: qs,
            extras: xs,
            f_ext: &wrenches,
        };
        self.pool
            .with(&self.model, |ws| f(&self.model, ws, &row, data))
            .py()?;
        Ok(Some(result))
    }
}
