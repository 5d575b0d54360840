//! Pair queries on PhysX's standalone broad phase (PxBroadPhase, the one a
//! scene runs): every sphere's box added in one update, the pairs it
//! reports as created read back. Each object gets its own dynamic filter
//! group, so no pair is filtered out. Bounds are float: each box is
//! widened by a relative 1e-6 (float_safe_box); the exact test in double
//! keeps the pairs. 2-D sets lie in z = 0.
use std::ffi::{c_char, c_int};

use physx_sys::*;
use stepbench_abi::*;

const PAIR_CAPS: u64 = SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_PAIR_QUERY;

pub static PAIR_METHODS: StaticMethods<3> = StaticMethods([
    sb_method {
        name: c"abp".as_ptr(),
        description: c"PxBroadPhase, automatic box pruning (ABP, the scene's default): all boxes in one update".as_ptr(),
        order: 0,
        capabilities: PAIR_CAPS,
    },
    sb_method {
        name: c"sap".as_ptr(),
        description: c"PxBroadPhase, sweep and prune (SAP)".as_ptr(),
        order: 0,
        capabilities: PAIR_CAPS,
    },
    sb_method {
        name: c"pabp".as_ptr(),
        description: c"PxBroadPhase, parallel ABP (run here on the calling thread)".as_ptr(),
        order: 0,
        capabilities: PAIR_CAPS,
    },
]);

pub unsafe extern "C" fn pairs(
    method: *const c_char,
    n: usize,
    dim: c_int,
    centers: *const f64,
    radii: *const f64,
    out: *mut sb_pair_output,
    err: *mut c_char,
    err_size: usize,
) -> sb_status {
    answer_pairs("physx", &PAIR_METHODS.0, method, n, dim, centers, radii, out, err, err_size, |q, sink| {
        let (name, dim, c, r) = (q.method, q.dim, q.centers, q.radii);
        let kind = match name {
            "sap" => PxBroadPhaseType::Sap,
            "pabp" => PxBroadPhaseType::Pabp,
            _ => PxBroadPhaseType::Abp,
        };
        // The broad phase allocates through the foundation.
        let _lock = crate::sdk::sdk().map_err(|e| (SB_ERR_INTERNAL, e))?;
        let t0 = now_ns();
        let desc = PxBroadPhaseDesc_new(kind);
        let broad_phase = phys_PxCreateBroadPhase(&desc);
        if broad_phase.is_null() {
            let why = crate::sdk::take_error().unwrap_or_default();
            return Err((SB_ERR_INTERNAL, format!("physx: PxCreateBroadPhase({name}) failed: {why}")));
        }
        let (mut lo, mut hi) = ([0.0; 3], [0.0; 3]);
        // PhysX reads the boxes with 16-byte loads, past the last one's 24
        // bytes (valgrind found it): one spare box ends the array.
        let bounds: Vec<PxBounds3> = (0..n + 1)
            .map(|i| {
                if i < n {
                    float_safe_box(c, r, dim, i, &mut lo, &mut hi);
                }
                if dim == 2 {
                    (lo[2], hi[2]) = (-1.0, 1.0);
                }
                PxBounds3 {
                    minimum: PxVec3 { x: lo[0] as f32, y: lo[1] as f32, z: lo[2] as f32 },
                    maximum: PxVec3 { x: hi[0] as f32, y: hi[1] as f32, z: hi[2] as f32 },
                }
            })
            .collect();
        let handles: Vec<u32> = (0..n as u32).collect();
        let groups: Vec<u32> = handles.iter().map(|&i| phys_PxGetBroadPhaseDynamicFilterGroup(i)).collect();
        let distances = vec![0.0f32; n];
        let t1 = now_ns();
        let update = PxBroadPhaseUpdateData_new(
            handles.as_ptr(),
            n as u32,
            std::ptr::null(),
            0,
            std::ptr::null(),
            0,
            bounds.as_ptr(),
            groups.as_ptr(),
            distances.as_ptr(),
            n as u32,
        );
        let mut results = PxBroadPhaseResults_new();
        PxBroadPhase_update_mut_1(broad_phase, &mut results, &update);
        if results.mNbCreatedPairs > 0 {
            let found = std::slice::from_raw_parts(results.mCreatedPairs, results.mNbCreatedPairs as usize);
            for pair in found {
                if !sink.offer(c, r, dim, pair.mID0 as usize, pair.mID1 as usize) {
                    break;
                }
            }
        }
        let t2 = now_ns();
        PxBroadPhase_release_mut(broad_phase);
        if let Some(why) = crate::sdk::take_error() {
            return Err((SB_ERR_INTERNAL, format!("physx: broad phase {name}: {why}")));
        }
        Ok((t1 - t0, t2 - t1))
    })
}
