//! Particle arrays between the engine and numpy.
//!
//! Out: the engine keeps fluid particles in grid order (array index ≠ id), so each array is
//! put into ascending-id order while it is built, in one pass into a fresh `Vec`, and that
//! `Vec` becomes the numpy array's buffer (`PyArray::from_owned_array` takes ownership): one
//! copy, the unavoidable one, and no second copy into numpy. Arrays are snapshots: later steps
//! do not change them, and writing to them does not change the simulation.
//!
//! In: any array-like (lists, float64 or int arrays, non-contiguous views) is converted to
//! float32 by numpy, then its shape is checked here with a message that says what is needed.

use glam::Vec3;
use numpy::ndarray::Array2;
use numpy::{AllowTypeChange, Element, PyArray1, PyArray2, PyArrayLikeDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::errors::value_error;

/// Where each particle (in the engine's array order) goes in ascending-id order.
pub enum IdOrder {
    /// The ids are exactly 0..n (no particle was removed): the id is the rank.
    Direct,
    /// Some ids are retired (popped bubbles): `rank[k]` is the rank of particle k's id.
    Ranked(Vec<u32>),
}

impl IdOrder {
    /// The order of `ids` (unique, as the engine guarantees). Linear time: a counting pass
    /// over the id range instead of a sort.
    pub fn of(ids: &[u32]) -> Self {
        let n = ids.len();
        let max = ids.iter().copied().max().map_or(0, |m| m as usize);
        if n == 0 || max < n {
            // n unique ids below n are a permutation of 0..n.
            return Self::Direct;
        }
        let mut rank_of_id = vec![u32::MAX; max + 1];
        for &id in ids {
            rank_of_id[id as usize] = 0;
        }
        for (next, r) in rank_of_id.iter_mut().filter(|r| **r == 0).enumerate() {
            *r = next as u32;
        }
        Self::Ranked(ids.iter().map(|&id| rank_of_id[id as usize]).collect())
    }

    #[inline]
    fn rank(&self, k: usize, ids: &[u32]) -> usize {
        match self {
            Self::Direct => ids[k] as usize,
            Self::Ranked(rank) => rank[k] as usize,
        }
    }

    /// `values` (engine order) in ascending-id order, mapped through `f`.
    pub fn gather<T: Copy, U: Copy + Default>(&self, ids: &[u32], values: &[T], f: impl Fn(T) -> U) -> Vec<U> {
        let mut out = vec![U::default(); values.len()];
        for (k, &v) in values.iter().enumerate() {
            out[self.rank(k, ids)] = f(v);
        }
        out
    }

    /// Vectors (engine order) as rows in ascending-id order: one pass that reads each vector
    /// once and writes it to its row.
    pub fn gather_vec3(&self, ids: &[u32], values: &[Vec3]) -> Vec<[f32; 3]> {
        // vec![[0.0; 3]; n] is a zeroed allocation (calloc): no separate pass before the writes.
        let mut out = vec![[0.0f32; 3]; values.len()];
        match self {
            Self::Direct => {
                for (&id, v) in ids.iter().zip(values) {
                    out[id as usize] = v.to_array();
                }
            }
            Self::Ranked(rank) => {
                for (&r, v) in rank.iter().zip(values) {
                    out[r as usize] = v.to_array();
                }
            }
        }
        out
    }
}

/// Rows of 3 floats as an (n, 3) numpy array that owns their buffer (no copy).
pub fn vec3_array(py: Python<'_>, rows: Vec<[f32; 3]>) -> Bound<'_, PyArray2<f32>> {
    let n = rows.len();
    let flat = flatten(rows);
    let array = Array2::from_shape_vec((n, 3), flat).expect("a buffer of 3 floats per particle");
    PyArray2::from_owned_array(py, array)
}

/// `[[f32; 3]]` → the same bytes as `[f32]`, without copying them.
fn flatten(v: Vec<[f32; 3]>) -> Vec<f32> {
    let mut v = std::mem::ManuallyDrop::new(v);
    let (ptr, len, capacity) = (v.as_mut_ptr(), v.len(), v.capacity());
    // SAFETY: [f32; 3] is three f32 with no padding and the same alignment, so the allocation
    // of `capacity` arrays is exactly that of 3·capacity floats (same size and alignment for
    // the allocator), and the first 3·len floats are initialised. The original Vec is not
    // dropped (ManuallyDrop), so the buffer keeps one owner.
    unsafe { Vec::from_raw_parts(ptr.cast::<f32>(), len * 3, capacity * 3) }
}

/// A `Vec` as a 1-D numpy array that owns it (no copy).
pub fn array1<T: Element>(py: Python<'_>, v: Vec<T>) -> Bound<'_, PyArray1<T>> {
    PyArray1::from_vec(py, v)
}

/// Reads an (n, 3) array-like of any numeric dtype as vectors; `expected` rows when given.
/// `what` names the argument in messages.
pub fn read_vec3(
    array: &PyArrayLikeDyn<'_, f32, AllowTypeChange>,
    what: &str,
    expected: Option<usize>,
) -> PyResult<Vec<Vec3>> {
    let shape = array.shape();
    let rows = expected.map_or_else(|| "n".to_owned(), |n| n.to_string());
    if shape.len() != 2 || shape[1] != 3 || expected.is_some_and(|n| shape[0] != n) {
        let got = shape_text(shape);
        let hint = if expected.is_some() { " (one row per fluid particle, in ascending id order)" } else { "" };
        return Err(value_error(format!("{what} must have shape ({rows}, 3){hint}; got shape {got}")));
    }
    let view = array.as_array();
    Ok(view.rows().into_iter().map(|r| Vec3::new(r[0], r[1], r[2])).collect())
}

/// `(6400, 3)`, `(12,)` or `()`, as numpy prints shapes.
pub fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!("({})", shape.iter().map(|d| d.to_string()).collect::<Vec<_>>().join(", ")),
    }
}
