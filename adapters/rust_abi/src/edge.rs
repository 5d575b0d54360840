//! What stands at the `extern "C"` edge of every entry point: `guard` turns
//! an error or a panic into a status and a one-line message in the host's
//! buffer (`write_error`), so nothing unwinds into the host, and `text`
//! reads the host's C strings.

use std::ffi::c_char;

use crate::plugin::{sb_status, SB_ERR_INTERNAL, SB_OK};

/// Writes `message` as one NUL-terminated line into the host's buffer,
/// cut to fit.
///
/// # Safety
/// `err` is NULL or points to `size` writable bytes.
pub unsafe fn write_error(err: *mut c_char, size: usize, message: &str) {
    if err.is_null() || size == 0 {
        return;
    }
    let line: String = message.chars().map(|c| if c == '\n' { ' ' } else { c }).collect();
    let bytes = line.as_bytes();
    let n = bytes.len().min(size - 1);
    std::ptr::copy_nonoverlapping(bytes.as_ptr() as *const c_char, err, n);
    *err.add(n) = 0;
}

/// Runs `body`, turning a panic into SB_ERR_INTERNAL with its message, so
/// no unwind reaches the host (release builds abort on panic anyway).
pub fn guard(err: *mut c_char, size: usize, body: impl FnOnce() -> Result<(), (sb_status, String)>) -> sb_status {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(body)) {
        Ok(Ok(())) => SB_OK,
        Ok(Err((status, message))) => {
            unsafe { write_error(err, size, &message) };
            status
        }
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            unsafe { write_error(err, size, &format!("internal error: {what}")) };
            SB_ERR_INTERNAL
        }
    }
}

/// A C string from the host as &str ("" for NULL or non-UTF-8).
///
/// # Safety
/// `s` is NULL or a NUL-terminated string alive for the borrow.
pub unsafe fn text<'a>(s: *const c_char) -> &'a str {
    if s.is_null() { "" } else { std::ffi::CStr::from_ptr(s).to_str().unwrap_or("") }
}
