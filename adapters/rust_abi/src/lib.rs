//! The stepbench plugin ABI in Rust: a field-for-field `#[repr(C)]` mirror
//! of `core/include/stepbench/plugin.h` and `scene.h`, written by hand and
//! checked against the C header by CTest (`abi.rust_layout` compares every
//! struct's size and field offsets as C and Rust compile them), plus the
//! few helpers every Rust plugin needs at the `extern "C"` edge.
//!
//! One module a concept, as on the C side:
//! - `plugin`, `scene`: the mirrors of the two headers (and the scene's
//!   arrays as slices);
//! - `edge`: `guard`, `write_error` and `text`, at every entry point;
//! - `needs`: what a scene needs of an engine, and refusing what it cannot
//!   express;
//! - `forces`: the scene's spring and drag forces as the core computes them;
//! - `options`: a plugin's options and method name, parsed and checked;
//! - `instance`: the `Instance` trait and the create/step/read/destroy
//!   entry points written once for it;
//! - `pairs`: pair queries (`answer_pairs`, `PairSink`);
//! - `descriptor`: `EngineParts`, `engine_descriptor`, `plugin_entry!`,
//!   `static_c_str!` and the statics a descriptor lives in.
//!
//! Everything is re-exported here, so a plugin writes `use stepbench_abi::*`
//! and names no module.
#![allow(non_camel_case_types)]

mod descriptor;
mod edge;
mod forces;
mod instance;
mod needs;
mod options;
mod pairs;
mod plugin;
mod scene;

pub use descriptor::*;
pub use edge::*;
pub use forces::*;
pub use instance::*;
pub use needs::*;
pub use options::*;
pub use pairs::*;
pub use plugin::*;
pub use scene::*;
