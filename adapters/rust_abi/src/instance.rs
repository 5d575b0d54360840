//! A plugin's instance behind the ABI's opaque `sb_instance`: the
//! `Instance` trait an engine's state implements, and the descriptor's
//! `create`, `step`, `read_state`, `read_bodies` and `destroy` written once
//! for every instance type, each behind `guard`.

use std::ffi::c_char;

use crate::edge::guard;
use crate::plugin::{sb_body_state, sb_instance, sb_status, SB_ERR_INTERNAL, SB_ERR_NUMERIC};

/// `read_state` for a state of `dof` numbers `read` fills: copied into the
/// host's arrays, either of which may be NULL.
///
/// # Safety
/// `x` and `v` are NULL or point to `dof` writable doubles.
pub unsafe fn copy_state(dof: usize, x: *mut f64, v: *mut f64, read: impl FnOnce(&mut [f64], &mut [f64])) {
    let (mut xs, mut vs) = (vec![0.0; dof], vec![0.0; dof]);
    read(&mut xs, &mut vs);
    if !x.is_null() {
        std::ptr::copy_nonoverlapping(xs.as_ptr(), x, dof);
    }
    if !v.is_null() {
        std::ptr::copy_nonoverlapping(vs.as_ptr(), v, dof);
    }
}

/// A plugin's instance, as the entry points below drive it.
pub trait Instance {
    /// Numbers in each of x and v: the scene's dimension per particle.
    fn dof(&self) -> usize;
    /// Positions and velocities now.
    ///
    /// # Safety
    /// The scene given at creation is alive.
    unsafe fn read(&self, x: &mut [f64], v: &mut [f64]);
    /// One step of h; the reason when the step fails (SB_ERR_NUMERIC).
    ///
    /// # Safety
    /// As for [`Instance::read`].
    unsafe fn step(&mut self, h: f64) -> Result<(), String>;
    /// The scene's rigid bodies now (ABI 1.3), `out.len()` = the scene's
    /// body_count, in its frames: q of the scene's body frame, world omega.
    /// An engine without rigid bodies keeps the default (never called: its
    /// descriptor's read_bodies is None).
    ///
    /// # Safety
    /// As for [`Instance::read`].
    unsafe fn read_bodies(&self, _out: &mut [sb_body_state]) -> Result<(), String> {
        Err("this engine has no rigid bodies".into())
    }
    /// How many rigid bodies the instance has (the scene's body_count).
    fn body_count(&self) -> usize {
        0
    }
}

/// `create` at the edge: `*out` cleared, the instance `make` returns boxed
/// into it, an error or a panic turned into a status and message.
///
/// # Safety
/// `out` is writable; `err` as for [`write_error`](crate::write_error).
pub unsafe fn create_instance<T: Instance>(
    out: *mut *mut sb_instance,
    err: *mut c_char,
    err_size: usize,
    make: impl FnOnce() -> Result<T, (sb_status, String)>,
) -> sb_status {
    *out = std::ptr::null_mut();
    guard(err, err_size, || {
        *out = Box::into_raw(Box::new(make()?)) as *mut sb_instance;
        Ok(())
    })
}

/// The descriptor's `step` for instances of T.
///
/// # Safety
/// `instance` came from [`create_instance`] with this T.
pub unsafe extern "C" fn step_instance<T: Instance>(instance: *mut sb_instance, h: f64, err: *mut c_char, err_size: usize) -> sb_status {
    guard(err, err_size, || (*(instance as *mut T)).step(h).map_err(|e| (SB_ERR_NUMERIC, e)))
}

/// The descriptor's `read_state` for instances of T: either array may be NULL.
///
/// # Safety
/// As for [`step_instance`]; x and v NULL or `dof` doubles each.
pub unsafe extern "C" fn read_state_instance<T: Instance>(instance: *mut sb_instance, x: *mut f64, v: *mut f64) -> sb_status {
    guard(std::ptr::null_mut(), 0, || {
        let instance = &*(instance as *const T);
        copy_state(instance.dof(), x, v, |xs, vs| instance.read(xs, vs));
        Ok(())
    })
}

/// The descriptor's `read_bodies` for instances of T: `body_count` states.
///
/// # Safety
/// As for [`step_instance`]; `out` points to `body_count` writable states.
pub unsafe extern "C" fn read_bodies_instance<T: Instance>(instance: *mut sb_instance, out: *mut sb_body_state) -> sb_status {
    guard(std::ptr::null_mut(), 0, || {
        let instance = &*(instance as *const T);
        let n = instance.body_count();
        if n == 0 {
            return Ok(());
        }
        let states = std::slice::from_raw_parts_mut(out, n);
        instance.read_bodies(states).map_err(|e| (SB_ERR_INTERNAL, e))
    })
}

/// The descriptor's `destroy` for instances of T (its Drop releases the
/// engine's objects).
///
/// # Safety
/// As for [`step_instance`], or NULL.
pub unsafe extern "C" fn destroy_instance<T>(instance: *mut sb_instance) {
    if !instance.is_null() {
        drop(Box::from_raw(instance as *mut T));
    }
}
