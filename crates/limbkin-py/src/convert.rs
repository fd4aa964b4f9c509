//! numpy ⇄ Rust: one conversion per argument, shape and value checks with messages that
//! name the argument, the expected and the received shape.

use numpy::npyffi::{_PyArray_GET_ITEM_DATA, NPY_ARRAY_ALIGNED, NPY_ARRAY_WRITEABLE};
use numpy::{
    PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyReadwriteArrayDyn, PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A checked, C-contiguous float64 input of shape `(width,)` or `(B, width)`.
pub struct Input<'py> {
    array: PyReadonlyArrayDyn<'py, f64>,
    /// `Some(B)` for a batch, `None` for a single vector.
    pub batch: Option<usize>,
}

impl<'py> Input<'py> {
    /// The data, row-major.
    pub fn data(&self) -> &[f64] {
        self.array.as_slice().expect("inputs are made C-contiguous")
    }

    /// Number of rows (1 for a single vector).
    pub fn rows(&self) -> usize {
        self.batch.unwrap_or(1)
    }
}

pub(crate) fn shape_str(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// Any array-like → C-contiguous float64 array (ints and float32 converted once; complex,
/// object and string data rejected with `TypeError`).
pub fn as_float_array<'py>(
    obj: &Bound<'py, PyAny>,
    name: &str,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
        if a.is_c_contiguous() && is_aligned(a) {
            return Ok(a.clone());
        }
    }
    let py = obj.py();
    let np = py.import("numpy")?;
    // numpy's own conversion errors (ragged nested lists …) get the argument's name
    let arr = np.call_method1("asarray", (obj,)).map_err(|e| {
        let text = e.value(py).to_string();
        if e.is_instance_of::<PyValueError>(py) {
            PyValueError::new_err(format!("{name}: cannot be read as an array ({text})"))
        } else {
            PyTypeError::new_err(format!("{name}: cannot be read as an array ({text})"))
        }
    })?;
    let kind: String = arr.getattr("dtype")?.getattr("kind")?.extract()?;
    match kind.as_str() {
        "i" | "u" | "f" => {}
        "b" => {
            return Err(PyTypeError::new_err(format!(
                "{name}: expected real numbers, got booleans"
            )))
        }
        "c" => {
            return Err(PyTypeError::new_err(format!(
                "{name}: complex values are not supported"
            )))
        }
        _ => {
            let dtype = arr.getattr("dtype")?.str()?.to_string();
            return Err(PyTypeError::new_err(format!(
                "{name}: expected real numbers, got an array of dtype {dtype}"
            )));
        }
    }
    // C-contiguous and aligned: `ascontiguousarray` alone returns an unaligned buffer as it
    // is (a float64 view at an odd byte offset), which cannot be read as `&[f64]`
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", np.getattr("float64")?)?;
    kwargs.set_item("requirements", "CA")?;
    let arr = np.call_method("require", (arr,), Some(&kwargs))?;
    Ok(arr.cast_into::<PyArrayDyn<f64>>()?)
}

/// Whether the array's data is aligned for its dtype (numpy's `flags.aligned`).
#[allow(unsafe_code)] // reads the array's flags
fn is_aligned(a: &Bound<'_, PyArrayDyn<f64>>) -> bool {
    // SAFETY: reading the flags field of a live array object.
    unsafe { (*_PyArray_GET_ITEM_DATA(a.as_array_ptr())).flags & NPY_ARRAY_ALIGNED != 0 }
}

pub(crate) fn check_finite(name: &str, data: &[f64], width: usize) -> PyResult<()> {
    // x·0 is 0 for a finite x and NaN for ±inf or NaN: one branch for the common case
    if data.iter().fold(0.0, |acc, &x| acc + x * 0.0) == 0.0 {
        return Ok(());
    }
    if let Some(i) = data.iter().position(|x| !x.is_finite()) {
        let at = if data.len() > width {
            format!("[{}, {}]", i / width, i % width)
        } else {
            format!("[{i}]")
        };
        return Err(PyValueError::new_err(format!(
            "{name}: NaN or inf at {name}{at}"
        )));
    }
    Ok(())
}

/// A vector of length `width` or a batch `(B, width)`, finite.
pub fn vectors<'py>(obj: &Bound<'py, PyAny>, name: &str, width: usize) -> PyResult<Input<'py>> {
    let arr = as_float_array(obj, name)?;
    let batch = match arr.shape() {
        [n] if *n == width => None,
        [b, n] if *n == width => Some(*b),
        other => {
            return Err(PyValueError::new_err(format!(
                "{name}: expected shape ({width},) or (B, {width}), got {}",
                shape_str(other)
            )))
        }
    };
    let array = arr
        .try_readonly()
        .map_err(|e| PyValueError::new_err(format!("{name}: cannot read the array ({e})")))?;
    let input = Input { array, batch };
    check_finite(name, input.data(), width)?;
    Ok(input)
}

/// A second argument that must have the same batch shape as the first (`qd` with `q`).
pub fn vectors_like<'py>(
    obj: &Bound<'py, PyAny>,
    name: &str,
    width: usize,
    like: &Input<'_>,
    like_name: &str,
) -> PyResult<Input<'py>> {
    let input = vectors(obj, name, width)?;
    if input.batch != like.batch {
        let shape = |b: Option<usize>| match b {
            Some(b) => format!("({b}, {width})"),
            None => format!("({width},)"),
        };
        return Err(PyValueError::new_err(format!(
            "{name}: expected shape {} like {like_name}, got {}",
            shape(like.batch),
            shape(input.batch)
        )));
    }
    Ok(input)
}

/// A fixed-shape finite matrix (e.g. a 4×4 transform), row-major.
pub fn fixed<'py>(obj: &Bound<'py, PyAny>, name: &str, shape: &[usize]) -> PyResult<Vec<f64>> {
    let arr = as_float_array(obj, name)?;
    if arr.shape() != shape {
        return Err(PyValueError::new_err(format!(
            "{name}: expected shape {}, got {}",
            shape_str(shape),
            shape_str(arr.shape())
        )));
    }
    let data = arr
        .try_readonly()
        .map_err(|e| PyValueError::new_err(format!("{name}: {e}")))?
        .as_slice()?
        .to_vec();
    check_finite(name, &data, *shape.last().unwrap_or(&1))?;
    Ok(data)
}

/// The output array: the user's `out` (checked: float64, C-contiguous, writeable, exact
/// shape) or a new one.
pub fn output<'py>(
    py: Python<'py>,
    out: Option<&Bound<'py, PyAny>>,
    shape: &[usize],
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    match out {
        None => Ok(PyArrayDyn::zeros(py, shape.to_vec(), false)),
        Some(o) => {
            let a = o
                .cast::<PyArrayDyn<f64>>()
                .map_err(|_| PyTypeError::new_err("out: expected a float64 numpy array"))?;
            if a.shape() != shape {
                return Err(PyValueError::new_err(format!(
                    "out: expected shape {}, got {}",
                    shape_str(shape),
                    shape_str(a.shape())
                )));
            }
            if !a.is_c_contiguous() {
                return Err(PyValueError::new_err("out: expected a C-contiguous array"));
            }
            if !is_aligned(a) {
                return Err(PyValueError::new_err(
                    "out: expected an aligned array (this one starts at an odd byte offset)",
                ));
            }
            Ok(a.clone())
        }
    }
}

/// Mutable access to an output array.
pub fn writable<'py>(a: &Bound<'py, PyArrayDyn<f64>>) -> PyResult<PyReadwriteArrayDyn<'py, f64>> {
    a.try_readwrite().map_err(|e| {
        PyValueError::new_err(format!(
            "out: cannot write the array ({e}); is it read-only or also an input?"
        ))
    })
}

/// The output shape: `item` with a leading batch axis when the input was batched.
pub fn batched_shape(batch: Option<usize>, item: &[usize]) -> Vec<usize> {
    let mut s = Vec::with_capacity(item.len() + 1);
    if let Some(b) = batch {
        s.push(b);
    }
    s.extend_from_slice(item);
    s
}

/// The data of `obj` when it is a C-contiguous float64 numpy array of shape `(width,)`,
/// borrowed without rust-numpy's borrow tracking (about 0.1 µs per array, the largest part
/// of a single call's overhead); `None` for anything else (the caller takes the general
/// path, which converts or reports).
///
/// # Safety
/// The slice must not outlive the GIL being held without a release in between (no other
/// Python code may run and mutate or free the array), and no mutable slice of an output
/// may overlap it (check with [`overlaps`]).
#[allow(unsafe_code)] // the one place inputs skip borrow tracking; the contract above
pub unsafe fn plain_vector<'a>(obj: &'a Bound<'_, PyAny>, width: usize) -> Option<&'a [f64]> {
    use numpy::npyffi::{
        _PyDataType_GET_ITEM_DATA, PyArray_Check, NPY_ARRAY_ALIGNED, NPY_ARRAY_C_CONTIGUOUS,
        NPY_TYPES,
    };
    let ptr = obj.as_ptr();
    // SAFETY: `ptr` is a live object; once it is known to be an ndarray its fields and its
    // dtype's fields may be read (the accessors know numpy 1's and 2's layouts). The data
    // pointer of an aligned, C-contiguous float64 array of shape (width,) holds `width`
    // f64; the lifetime and aliasing are the caller's (see above).
    // (Fields read directly: rust-numpy's cast also fetches and compares a dtype object,
    // ~5 ns per input of a 0.2 µs call.)
    unsafe {
        if PyArray_Check(obj.py(), ptr) == 0 {
            return None;
        }
        let a = &*_PyArray_GET_ITEM_DATA(ptr.cast());
        let wanted = NPY_ARRAY_C_CONTIGUOUS | NPY_ARRAY_ALIGNED;
        if a.nd != 1 || *a.dimensions != width as isize || a.flags & wanted != wanted {
            return None;
        }
        let d = &*_PyDataType_GET_ITEM_DATA(a.descr);
        // float64 in the machine's byte order ('=' native, or '<' / '>' spelled out)
        let native = if cfg!(target_endian = "little") {
            b'<'
        } else {
            b'>'
        };
        if d.type_num != NPY_TYPES::NPY_DOUBLE as i32
            || !(d.byteorder as u8 == b'=' || d.byteorder as u8 == native)
        {
            return None;
        }
        Some(std::slice::from_raw_parts(a.data.cast::<f64>(), width))
    }
}

/// `obj` as a writeable, C-contiguous float64 array of exactly `shape`; `None` for anything
/// else (the general path [`output`] reports what is wrong).
#[allow(unsafe_code)] // reads the array's flags
pub fn plain_output<'py>(
    obj: &Bound<'py, PyAny>,
    shape: &[usize],
) -> Option<Bound<'py, PyArrayDyn<f64>>> {
    let a = obj.cast::<PyArrayDyn<f64>>().ok()?;
    // SAFETY: reading the flags field of a live array object.
    let flags = unsafe { (*_PyArray_GET_ITEM_DATA(a.as_array_ptr())).flags };
    let writeable_aligned = flags & (NPY_ARRAY_WRITEABLE | NPY_ARRAY_ALIGNED)
        == NPY_ARRAY_WRITEABLE | NPY_ARRAY_ALIGNED;
    (a.shape() == shape && a.is_c_contiguous() && writeable_aligned).then(|| a.clone())
}

/// Whether two slices share memory.
pub fn overlaps(a: &[f64], b: &[f64]) -> bool {
    let (a, b) = (a.as_ptr_range(), b.as_ptr_range());
    a.start < b.end && b.start < a.end
}

/// A new float64 array of `shape` whose entries are not initialized: for outputs of which
/// every entry is written before Python sees them (the batched methods' rows). Skips
/// numpy's zeroing, which for a large batch costs as much as computing FK: the first touch
/// of fresh pages. Small ones (a single state's result) get pooled memory
/// ([`crate::result_memory`]).
#[allow(unsafe_code)] // uninitialized memory, written in full by the caller
pub fn uninit_output<'py>(py: Python<'py>, shape: &[usize]) -> Bound<'py, PyArrayDyn<f64>> {
    // SAFETY: f64 has no invalid bit patterns; the callers overwrite every entry (see
    // `Robot::per_row`), and an error drops the array before Python can read it.
    crate::result_memory::uninit_pooled(py, shape)
        .unwrap_or_else(|| unsafe { PyArrayDyn::new(py, shape, false) })
}
