//! The PhysX SDK objects a process may hold only one of: the foundation,
//! the physics object and the CPU dispatcher. Created on the first instance,
//! shared by every instance after it, released when the host unloads the
//! module (so nothing is lost to a leak check).
use std::cell::RefCell;
use std::ffi::{c_char, c_void, CStr};
use std::ptr::null_mut;
use std::sync::{Mutex, MutexGuard};

use physx_sys::*;

/// The PhysX release physx-sys 0.11.5 builds. PxCreateFoundation checks it
/// against the library's own, so a crate update that changed it fails at
/// the first instance instead of reporting a stale version.
pub const PHYSX_VERSION: (u32, u32, u32) = (5, 1, 3);
pub const PHYSX_VERSION_TEXT: &str = "5.1.3";

pub struct Sdk {
    pub physics: *mut PxPhysics,
    pub dispatcher: *mut PxDefaultCpuDispatcher,
    foundation: *mut PxFoundation,
    error_callback: *mut PxErrorCallback,
}

// The objects are used only under SDK's mutex (creation and release of
// scenes and actors) or by the one thread stepping a scene.
unsafe impl Send for Sdk {}

static SDK: Mutex<Option<Sdk>> = Mutex::new(None);

thread_local! {
    /// The first error PhysX reported on this thread since `take_error`.
    /// The dispatcher has no worker threads: PhysX reports on the caller's.
    static FIRST_ERROR: RefCell<Option<String>> = const { RefCell::new(None) };
}

/// PhysX's errors go here instead of its default callback (which prints):
/// the first is kept for the entry point to return; warnings and debug
/// information are dropped, since a plugin says nothing on stdout.
unsafe extern "C" fn note_error(code: PxErrorCode, message: *const i8, _file: *const i8, _line: u32, _user: *const c_void) {
    let serious = PxErrorCode::InvalidParameter as i32
        | PxErrorCode::InvalidOperation as i32
        | PxErrorCode::OutOfMemory as i32
        | PxErrorCode::InternalError as i32
        | PxErrorCode::Abort as i32;
    if code as i32 & serious == 0 {
        return;
    }
    let text = if message.is_null() { String::new() } else { CStr::from_ptr(message as *const c_char).to_string_lossy().into_owned() };
    FIRST_ERROR.with(|e| {
        e.borrow_mut().get_or_insert(text);
    });
}

/// The first error PhysX reported on this thread since the last call.
pub fn take_error() -> Option<String> {
    FIRST_ERROR.with(|e| e.borrow_mut().take())
}

/// The process's SDK, created on first use, locked for the caller.
pub fn sdk() -> Result<MutexGuard<'static, Option<Sdk>>, String> {
    let mut guard = lock();
    if guard.is_none() {
        *guard = Some(unsafe { create()? });
    }
    Ok(guard)
}

unsafe fn create() -> Result<Sdk, String> {
    let (major, minor, patch) = PHYSX_VERSION;
    let error_callback = create_error_callback(note_error, null_mut());
    let allocator = get_default_allocator() as *mut PxAllocatorCallback;
    let foundation = phys_PxCreateFoundation(version(major, minor, patch), allocator, error_callback);
    if foundation.is_null() {
        let why = take_error().unwrap_or_default();
        return Err(format!("physx: PxCreateFoundation({PHYSX_VERSION_TEXT}) failed: {why}"));
    }
    let scale = PxTolerancesScale_new(1.0, 10.0);
    let physics = phys_PxCreatePhysics(version(major, minor, patch), foundation, &scale, false, null_mut(), null_mut());
    if physics.is_null() {
        PxFoundation_release_mut(foundation);
        return Err(format!("physx: PxCreatePhysics failed: {}", take_error().unwrap_or_default()));
    }
    // No worker threads: simulate() runs its tasks on the stepping thread,
    // so a step is one thread's work as in every other plugin.
    let dispatcher = phys_PxDefaultCpuDispatcherCreate(0, null_mut(), PxDefaultCpuDispatcherWaitForWorkMode::WaitForWork, 0);
    Ok(Sdk { physics, dispatcher, foundation, error_callback })
}

/// The SDK's lock without creating it (releasing a world's objects).
pub fn lock() -> MutexGuard<'static, Option<Sdk>> {
    SDK.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// Runs when the host unloads the module (its .fini_array): scenes are all
/// released by then (the host destroys instances before unloading).
extern "C" fn release_at_unload() {
    let mut guard = lock();
    if let Some(sdk) = guard.take() {
        unsafe {
            PxDefaultCpuDispatcher_release_mut(sdk.dispatcher);
            PxPhysics_release_mut(sdk.physics);
            PxFoundation_release_mut(sdk.foundation);
            PxErrorCallback_delete(sdk.error_callback);
        }
    }
}

#[used]
#[link_section = ".fini_array"]
static RELEASE_AT_UNLOAD: extern "C" fn() = release_at_unload;
