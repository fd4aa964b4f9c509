//! The memory of small results (a single state's pose, Jacobian, mass matrix …): numpy
//! arrays that own their data, as any other, but whose data comes from blocks this module
//! keeps per thread instead of from `malloc`.
//!
//! Why: a loop of single calls that keeps its results (`[robot.fk(q) for q in Q]`) makes
//! thousands of live blocks of one size, which empties numpy's small-block cache (seven
//! blocks per size); each result then costs glibc's `malloc` and `free` of a chunk too
//! large for its fast bins (coalescing with its neighbours on free, splitting on the next
//! `malloc`), plus the lookup of numpy's memory handler in a context variable. Profiled on
//! `fk`: 14 % and 4 % of the call.
//!
//! How (NEP 49, numpy ≥ 1.22): every numpy array carries the memory handler that frees and
//! reallocates its data (`PyArray_HANDLER`). A result's data block is taken from this
//! thread's free list of its size class, the array is made around it, marked as owning it
//! (`NPY_ARRAY_OWNDATA`) and given this module's handler, so numpy hands the block back
//! here when the array dies (on whatever thread holds the GIL then) and `resize` goes
//! through [`realloc`]. Users see an ordinary array: `flags.owndata`, no `base`.
//!
//! A block is `HEADER` bytes holding its total size, then the data (16-byte aligned).
//! Sizes are rounded up to a multiple of [`CLASS`]; totals up to [`POOLED`] are pooled,
//! larger ones (never made here: big results keep numpy's own memory) are plain
//! allocations. A thread keeps at most [`CACHE_LIMIT`] (32 MiB) of free blocks, freed when
//! the thread ends; beyond that a block goes back to the system.

// An allocator and numpy's C API: raw blocks, handler callbacks, array fields. Each unsafe
// operation states its contract; nothing unsafe leaves this module but `uninit_pooled`'s
// uninitialized entries, which its callers overwrite (as for `convert::uninit_output`).
#![allow(unsafe_code)]

use numpy::npyffi::{
    get_type_object, npy_intp, NpyTypes, PyArrayObject, NPY_ARRAY_CARRAY, NPY_ARRAY_OWNDATA,
    PY_ARRAY_API,
};
use numpy::{Element, PyArrayDescrMethods, PyArrayDyn};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use std::alloc::{alloc, dealloc, Layout};
use std::cell::RefCell;
use std::ffi::c_void;
use std::ptr::{self, NonNull};

/// Bytes before the data: the block's total size (and padding to 16).
const HEADER: usize = 16;
/// Granularity of the pooled block sizes.
const CLASS: usize = 16;
/// Number of pooled size classes: totals of `CLASS`, `2·CLASS`, … `CLASSES·CLASS` bytes.
const CLASSES: usize = 256;
/// Largest pooled block (4 KiB: a 22 × 22 matrix of f64).
pub(crate) const POOLED: usize = CLASS * CLASSES;
/// Free bytes a thread keeps for reuse. Blocks of one size serve only that size, so the
/// limit must hold every size a loop of results uses at its peak: `make compare` keeps
/// 10,000 results of each of 8 sizes alive in turn (16 MB); with 8 MiB, the sizes used
/// last found the cache full of the others' blocks and went back to `malloc`.
const CACHE_LIMIT: usize = 32 << 20;
/// Alignment of every block (and so of the data, `HEADER` being a multiple of it).
const ALIGN: usize = 16;

/// One thread's free blocks, by size class, and its counts (for the tests).
struct Pool {
    free: [Vec<NonNull<u8>>; CLASSES],
    cached_bytes: usize,
    /// Blocks handed out minus blocks handed back on this thread.
    outstanding: isize,
}

impl Drop for Pool {
    fn drop(&mut self) {
        for (c, list) in self.free.iter_mut().enumerate() {
            for block in list.drain(..) {
                // SAFETY: pooled blocks of class `c` were allocated with this layout.
                unsafe { dealloc(block.as_ptr(), layout((c + 1) * CLASS)) };
            }
        }
    }
}

thread_local! {
    static POOL: RefCell<Pool> = const {
        RefCell::new(Pool {
            free: [const { Vec::new() }; CLASSES],
            cached_bytes: 0,
            outstanding: 0,
        })
    };
}

fn layout(total: usize) -> Layout {
    // `total` is a positive multiple of ALIGN below isize::MAX (checked by the callers)
    Layout::from_size_align(total, ALIGN).expect("block layout")
}

/// The total block size for `size` data bytes (`None` on overflow).
fn block_total(size: usize) -> Option<usize> {
    let total = size.max(1).checked_add(HEADER + CLASS - 1)? / CLASS * CLASS;
    (total <= isize::MAX as usize / 2).then_some(total)
}

/// `size` bytes of data, 16-byte aligned, or null when the system is out of memory.
fn allocate(size: usize) -> *mut u8 {
    let Some(total) = block_total(size) else {
        return ptr::null_mut();
    };
    let reused = if total <= POOLED {
        POOL.try_with(|p| {
            let mut p = p.try_borrow_mut().ok()?;
            let block = p.free[total / CLASS - 1].pop()?;
            p.cached_bytes -= total;
            p.outstanding += 1;
            Some(block)
        })
        .ok()
        .flatten()
    } else {
        None
    };
    let block = match reused {
        Some(b) => b.as_ptr(),
        None => {
            // SAFETY: a non-zero size
            let b = unsafe { alloc(layout(total)) };
            if b.is_null() {
                return b;
            }
            if total <= POOLED {
                let _ = POOL.try_with(|p| {
                    if let Ok(mut p) = p.try_borrow_mut() {
                        p.outstanding += 1;
                    }
                });
            }
            b
        }
    };
    // SAFETY: the block has `total ≥ HEADER + 1` bytes, aligned for usize
    unsafe {
        block.cast::<usize>().write(total);
        block.add(HEADER)
    }
}

/// The total size of the block whose data starts at `data`.
///
/// # Safety
/// `data` came from [`allocate`] and was not yet released.
unsafe fn total_of(data: *mut u8) -> usize {
    unsafe { data.sub(HEADER).cast::<usize>().read() }
}

/// Hands the block of `data` back: to this thread's free list, or to the system.
///
/// # Safety
/// `data` came from [`allocate`] and is not used afterwards.
unsafe fn release(data: *mut u8) {
    let total = unsafe { total_of(data) };
    let block = unsafe { data.sub(HEADER) };
    if total <= POOLED {
        let kept = POOL
            .try_with(|p| {
                let Ok(mut p) = p.try_borrow_mut() else {
                    return false;
                };
                p.outstanding -= 1;
                if p.cached_bytes + total > CACHE_LIMIT {
                    return false;
                }
                p.cached_bytes += total;
                // SAFETY: `block` is non-null (it came from an allocation)
                p.free[total / CLASS - 1].push(unsafe { NonNull::new_unchecked(block) });
                true
            })
            .unwrap_or(false);
        if kept {
            return;
        }
    }
    // SAFETY: allocated with this layout in `allocate`
    unsafe { dealloc(block, layout(total)) };
}

// ---------------------------------------------------------------- numpy's memory handler

/// numpy's `PyDataMemAllocator` (ndarraytypes.h, version 1).
#[repr(C)]
struct Allocator {
    ctx: *mut c_void,
    malloc: unsafe extern "C" fn(*mut c_void, usize) -> *mut c_void,
    calloc: unsafe extern "C" fn(*mut c_void, usize, usize) -> *mut c_void,
    realloc: unsafe extern "C" fn(*mut c_void, *mut c_void, usize) -> *mut c_void,
    free: unsafe extern "C" fn(*mut c_void, *mut c_void, usize),
}

/// numpy's `PyDataMem_Handler`.
#[repr(C)]
struct Handler {
    name: [u8; 127],
    version: u8,
    allocator: Allocator,
}

// SAFETY: the handler is immutable; its context pointer is null and never dereferenced.
unsafe impl Sync for Handler {}

const fn handler_name() -> [u8; 127] {
    let text = b"limbkin_results";
    let mut name = [0u8; 127];
    let mut i = 0;
    while i < text.len() {
        name[i] = text[i];
        i += 1;
    }
    name
}

static HANDLER: Handler = Handler {
    name: handler_name(),
    version: 1,
    allocator: Allocator {
        ctx: ptr::null_mut(),
        malloc: np_malloc,
        calloc: np_calloc,
        realloc: np_realloc,
        free: np_free,
    },
};

unsafe extern "C" fn np_malloc(_ctx: *mut c_void, size: usize) -> *mut c_void {
    allocate(size).cast()
}

unsafe extern "C" fn np_calloc(_ctx: *mut c_void, n: usize, each: usize) -> *mut c_void {
    let Some(size) = n.checked_mul(each) else {
        return ptr::null_mut();
    };
    let data = allocate(size);
    if !data.is_null() {
        // SAFETY: `data` has at least `size` bytes
        unsafe { data.write_bytes(0, size) };
    }
    data.cast()
}

/// numpy passes the new size only: the old one is in the block's header.
unsafe extern "C" fn np_realloc(_ctx: *mut c_void, data: *mut c_void, size: usize) -> *mut c_void {
    let data = data.cast::<u8>();
    if data.is_null() {
        return allocate(size).cast();
    }
    // SAFETY: numpy passes a live block of this handler
    let capacity = unsafe { total_of(data) } - HEADER;
    if size <= capacity {
        return data.cast();
    }
    let new = allocate(size);
    if !new.is_null() {
        // SAFETY: both blocks hold at least the bytes copied; `data` is released once
        unsafe {
            ptr::copy_nonoverlapping(data, new, capacity.min(size));
            release(data);
        }
    }
    new.cast()
}

unsafe extern "C" fn np_free(_ctx: *mut c_void, data: *mut c_void, _size: usize) {
    if !data.is_null() {
        // SAFETY: numpy frees blocks of this handler once
        unsafe { release(data.cast()) };
    }
}

/// The handler capsule (named `mem_handler`, as numpy requires), made once; `None` when
/// this numpy predates per-array handlers (1.22) or the capsule cannot be made.
fn handler_capsule(py: Python<'_>) -> Option<&Py<PyAny>> {
    static CAPSULE: PyOnceLock<Option<Py<PyAny>>> = PyOnceLock::new();
    CAPSULE
        .get_or_init(py, || {
            // NPY_1_22_API_VERSION: arrays carry `mem_handler`
            // SAFETY: a call into numpy's C API table with the GIL held
            if unsafe { PY_ARRAY_API.PyArray_GetNDArrayCFeatureVersion(py) } < 0x0000_000f {
                return None;
            }
            // SAFETY: the pointer is to a static; the name is a static C string
            let raw = unsafe {
                pyo3::ffi::PyCapsule_New(
                    ptr::addr_of!(HANDLER) as *mut c_void,
                    c"mem_handler".as_ptr(),
                    None,
                )
            };
            // SAFETY: a new reference or null (with an exception set, cleared here)
            unsafe { Bound::from_owned_ptr_or_err(py, raw) }
                .ok()
                .map(Bound::unbind)
        })
        .as_ref()
}

/// numpy's `PyArrayObject_fields` up to `mem_handler` (numpy ≥ 1.22; the layout the
/// public inline `PyArray_HANDLER` reads).
#[repr(C)]
struct ArrayFields {
    head: PyArrayObject,
    buffer_info: *mut c_void,
    mem_handler: *mut pyo3::ffi::PyObject,
}

/// A new C-contiguous float64 array of `shape` (at most 4 axes, at most [`POOLED`] bytes
/// with its header) whose entries are not initialized, in pooled memory; `None` when the
/// pool cannot serve it (the caller takes numpy's memory). The caller writes every entry
/// before Python can read it.
pub(crate) fn uninit_pooled<'py>(
    py: Python<'py>,
    shape: &[usize],
) -> Option<Bound<'py, PyArrayDyn<f64>>> {
    if shape.len() > 4 {
        return None;
    }
    let len: usize = shape.iter().product();
    let nbytes = len.checked_mul(8)?;
    if block_total(nbytes)? > POOLED {
        return None;
    }
    let capsule = handler_capsule(py)?;
    let mut dims = [0 as npy_intp; 4];
    for (d, &s) in dims.iter_mut().zip(shape) {
        *d = s as npy_intp;
    }
    let data = allocate(nbytes);
    if data.is_null() {
        return None;
    }
    // SAFETY: numpy's constructor with the GIL held (it steals the dtype reference); the
    // data block holds `nbytes` bytes, 16-byte aligned. On success the array is marked as
    // owning the block and given this module's handler (a new reference), which is how
    // numpy frees it; on failure the block is released here.
    unsafe {
        let array = PY_ARRAY_API.PyArray_NewFromDescr(
            py,
            get_type_object(py, NpyTypes::PyArray_Type),
            f64::get_dtype(py).into_dtype_ptr(),
            shape.len() as std::ffi::c_int,
            dims.as_mut_ptr(),
            ptr::null_mut(),
            data.cast(),
            NPY_ARRAY_CARRAY,
            ptr::null_mut(),
        );
        if array.is_null() {
            release(data);
            let _ = PyErr::take(py);
            return None;
        }
        let fields = array.cast::<ArrayFields>();
        (*fields).head.fields.flags |= NPY_ARRAY_OWNDATA;
        (*fields).mem_handler = capsule.clone_ref(py).into_ptr();
        Some(Bound::from_owned_ptr(py, array).cast_into_unchecked())
    }
}

/// This thread's pool: `(blocks out, free blocks kept, bytes kept)` — for the tests.
#[pyfunction]
pub(crate) fn _result_memory() -> (isize, usize, usize) {
    POOL.with_borrow(|p| {
        (
            p.outstanding,
            p.free.iter().map(Vec::len).sum(),
            p.cached_bytes,
        )
    })
}
