//! What `create` parses from the host's strings besides the scene: its
//! options (name and value pairs, checked against the names a plugin knows;
//! integers and numbers range-checked; the `substeps` every Rust plugin
//! takes) and which of a plugin's two dynamics methods is named. Each
//! failure is one line naming the option or method and what was expected.

use std::ffi::c_char;

use crate::edge::text;
use crate::plugin::{sb_option, sb_status, SB_ERR_INVALID};

/// The host's options as (name, value) pairs.
///
/// # Safety
/// `options` points to `count` options (or count is 0).
pub unsafe fn options<'a>(options: *const sb_option, count: usize) -> Vec<(&'a str, &'a str)> {
    if count == 0 || options.is_null() {
        return Vec::new();
    }
    std::slice::from_raw_parts(options, count).iter().map(|o| (text(o.name), text(o.value))).collect()
}

/// An option's value as an integer in [lo, hi], or the one-line reason.
pub fn option_count(name: &str, value: &str, lo: usize, hi: usize) -> Result<usize, String> {
    match value.parse::<usize>() {
        Ok(n) if (lo..=hi).contains(&n) => Ok(n),
        _ => Err(format!("option {name}: expected an integer in [{lo}, {hi}], got \"{value}\"")),
    }
}

/// The host's options as (name, value) pairs, or SB_ERR_INVALID naming the
/// first whose name is not in `known` (and listing those that are).
///
/// # Safety
/// As for [`options`].
pub unsafe fn known_options<'a>(
    engine: &str,
    opts: *const sb_option,
    count: usize,
    known: &[&str],
) -> Result<Vec<(&'a str, &'a str)>, (sb_status, String)> {
    let given = options(opts, count);
    if let Some((name, _)) = given.iter().find(|(name, _)| !known.contains(name)) {
        return Err((SB_ERR_INVALID, format!("{engine}: unknown option \"{name}\" ({})", known.join(", "))));
    }
    Ok(given)
}

/// An option's value as a number in [lo, hi], or the one-line reason.
pub fn option_number(name: &str, value: &str, lo: f64, hi: f64) -> Result<f64, String> {
    match value.parse::<f64>() {
        Ok(x) if x >= lo && x <= hi => Ok(x),
        _ => Err(format!("option {name}: expected a number in [{lo}, {hi}], got \"{value}\"")),
    }
}

/// `substeps=N` (1 .. 1000, default 1), the option every Rust plugin takes.
pub fn substeps_value(value: &str) -> Result<usize, (sb_status, String)> {
    option_count("substeps", value, 1, 1000).map_err(|e| (SB_ERR_INVALID, e))
}

/// The options of a plugin whose only option is `substeps=N`: N, or
/// SB_ERR_INVALID naming the option `engine` does not know.
///
/// # Safety
/// As for [`options`].
pub unsafe fn substeps_option(engine: &str, opts: *const sb_option, count: usize) -> Result<usize, (sb_status, String)> {
    let mut substeps = 1;
    for (_, value) in known_options(engine, opts, count, &["substeps"])? {
        substeps = substeps_value(value)?;
    }
    Ok(substeps)
}

/// Which of a plugin's two dynamics methods `method` names: `forces`
/// (false) or `native`, its engine's own springs (true); SB_ERR_INVALID
/// naming both otherwise.
///
/// # Safety
/// As for [`text`].
pub unsafe fn native_springs_method(engine: &str, method: *const c_char, native: &str) -> Result<bool, (sb_status, String)> {
    match text(method) {
        "forces" => Ok(false),
        name if name == native => Ok(true),
        other => Err((SB_ERR_INVALID, format!("{engine}: no method \"{other}\" (forces, {native})"))),
    }
}
