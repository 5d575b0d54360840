//! Pair queries (ABI 1.1): the descriptor's `pairs` at the edge
//! (`answer_pairs`, which checks the method and dimension), and the host's
//! output buffer behind `PairSink`, which keeps a candidate of the engine's
//! broad phase only if the exact test in double (`spheres_overlap`) passes,
//! so every method's set is brute force's; with the float-safe box and the
//! clock the queries time themselves by.

use std::ffi::{c_char, c_int};
use std::sync::OnceLock;
use std::time::Instant;

use crate::edge::{guard, text};
use crate::plugin::{
    sb_counter, sb_method, sb_pair_output, sb_status, SB_CAP_DIM2, SB_CAP_DIM3, SB_ERR_INVALID, SB_ERR_NOMEM,
    SB_ERR_UNSUPPORTED,
};

/// The exact test every pair method ends with: |c_i - c_j| < r_i + r_j, in
/// double, as the host's brute force computes it.
pub fn spheres_overlap(centers: &[f64], radii: &[f64], dim: usize, i: usize, j: usize) -> bool {
    let d2: f64 = (0..dim).map(|k| (centers[i * dim + k] - centers[j * dim + k]).powi(2)).sum();
    let reach = radii[i] + radii[j];
    d2 < reach * reach
}

/// The axis-aligned box of sphere i, widened for an engine that stores
/// boxes in float: by a relative 1e-6 of the sphere's extent, so that
/// rounding to float never loses an overlapping pair. `lo`, `hi`: `dim`
/// numbers each.
pub fn float_safe_box(centers: &[f64], radii: &[f64], dim: usize, i: usize, lo: &mut [f64], hi: &mut [f64]) {
    let extent: f64 = (0..dim).map(|k| centers[i * dim + k].abs()).sum::<f64>() + radii[i];
    let pad = radii[i] + 1e-6 * extent + 1e-30;
    for k in 0..dim {
        lo[k] = centers[i * dim + k] - pad;
        hi[k] = centers[i * dim + k] + pad;
    }
}

/// The host's pair buffer, filled through its `grow`.
pub struct PairSink {
    out: *mut sb_pair_output,
    /// Pairs the engine's broad phase proposed (the "candidates" counter).
    pub candidates: f64,
    failed: bool,
}

impl PairSink {
    /// # Safety
    /// `out` is the host's output, alive for the query.
    pub unsafe fn new(out: *mut sb_pair_output) -> PairSink {
        PairSink { out, candidates: 0.0, failed: false }
    }

    /// Counts candidate (i, j) and keeps it if the spheres overlap; false
    /// once the host's buffer could not grow (stop the query).
    pub fn offer(&mut self, centers: &[f64], radii: &[f64], dim: usize, i: usize, j: usize) -> bool {
        if self.failed {
            return false;
        }
        self.candidates += 1.0;
        if spheres_overlap(centers, radii, dim, i, j) {
            self.push(i.min(j) as u32, i.max(j) as u32);
        }
        !self.failed
    }

    fn push(&mut self, i: u32, j: u32) {
        unsafe {
            let out = &mut *self.out;
            if out.count == out.capacity {
                let wanted = if out.capacity == 0 { 1024 } else { 2 * out.capacity };
                let grown = match out.grow {
                    Some(grow) => grow(self.out, wanted) == 0,
                    None => false,
                };
                if !grown {
                    self.failed = true;
                    return;
                }
            }
            *out.pairs.add(2 * out.count) = i;
            *out.pairs.add(2 * out.count + 1) = j;
            out.count += 1;
        }
    }

    /// How a pair query ends: build and query times and the candidates
    /// counter on success, SB_ERR_NOMEM when the buffer could not grow.
    pub fn finish(self, n: usize, build_ns: u64, query_ns: u64) -> Result<(), (sb_status, String)> {
        if self.failed {
            return Err((SB_ERR_NOMEM, format!("out of memory for the pairs of {n} spheres")));
        }
        unsafe {
            let out = &mut *self.out;
            out.build_ns = build_ns;
            out.query_ns = query_ns;
            out.counter_count = 1;
            out.counters[0] = sb_counter { name: c"candidates".as_ptr(), value: self.candidates };
        }
        Ok(())
    }
}

/// Nanoseconds since an arbitrary start (the monotonic clock).
pub fn now_ns() -> u64 {
    static START: OnceLock<Instant> = OnceLock::new();
    START.get_or_init(Instant::now).elapsed().as_nanos() as u64
}

/// A pair query as the engine's code receives it from [`answer_pairs`]:
/// the method (one of the plugin's), the dimension, n·dim centres, n radii.
pub struct PairQuery<'a> {
    pub method: &'a str,
    pub dim: usize,
    pub centers: &'a [f64],
    pub radii: &'a [f64],
}

/// The descriptor's `pairs` at the edge: the method and dimension checked
/// against `methods`, `query` run with the host's buffer behind a
/// [`PairSink`] and returning its (build, query) times, the counters set,
/// an error or a panic turned into a status and message.
///
/// # Safety
/// The arguments are the host's, as `sb_pairs_fn` receives them.
#[allow(clippy::too_many_arguments)]
pub unsafe fn answer_pairs(
    engine: &str,
    methods: &[sb_method],
    method: *const c_char,
    n: usize,
    dim: c_int,
    centers: *const f64,
    radii: *const f64,
    out: *mut sb_pair_output,
    err: *mut c_char,
    err_size: usize,
    query: impl FnOnce(PairQuery, &mut PairSink) -> Result<(u64, u64), (sb_status, String)>,
) -> sb_status {
    guard(err, err_size, || {
        let (name, d, c, r) = pair_inputs(engine, method, methods, n, dim, centers, radii)?;
        let mut sink = PairSink::new(out);
        let (build_ns, query_ns) = query(PairQuery { method: name, dim: d, centers: c, radii: r }, &mut sink)?;
        sink.finish(n, build_ns, query_ns)
    })
}

/// A pair query's inputs as slices, its method checked against `methods`
/// and its dimension against the method's SB_CAP_DIM2 / SB_CAP_DIM3 bits.
///
/// # Safety
/// `centers` and `radii` point to n·dim and n doubles (or n is 0).
unsafe fn pair_inputs<'a>(
    engine: &str,
    method: *const c_char,
    methods: &[sb_method],
    n: usize,
    dim: c_int,
    centers: *const f64,
    radii: *const f64,
) -> Result<(&'a str, usize, &'a [f64], &'a [f64]), (sb_status, String)> {
    let name = text(method);
    let Some(m) = methods.iter().find(|m| text(m.name) == name) else {
        let names: Vec<&str> = methods.iter().map(|m| text(m.name)).collect();
        return Err((SB_ERR_INVALID, format!("engine {engine} has no pair method \"{name}\" ({})", names.join(", "))));
    };
    let bit = if dim == 2 { SB_CAP_DIM2 } else { SB_CAP_DIM3 };
    if (dim != 2 && dim != 3) || m.capabilities & bit == 0 {
        return Err((SB_ERR_UNSUPPORTED, format!("pair method {engine}/{name} cannot take a {dim}-D sphere set")));
    }
    let d = dim as usize;
    let (c, r) = if n == 0 {
        (&[][..], &[][..])
    } else {
        (std::slice::from_raw_parts(centers, n * d), std::slice::from_raw_parts(radii, n))
    };
    Ok((name, d, c, r))
}
