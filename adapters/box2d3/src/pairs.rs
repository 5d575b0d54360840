//! Pair queries on Box2D v3's b2DynamicTree (2-D): one proxy per circle,
//! then each proxy's box queried against the tree. Boxes are float, so
//! each is widened by a relative 1e-6 (float_safe_box) and no overlapping
//! pair is lost to rounding; the exact test in double keeps the pairs.
use std::ffi::{c_char, c_int, c_void};

use boxdd_sys::ffi::*;
use stepbench_abi::*;

const PAIR_CAPS: u64 = SB_CAP_DIM2 | SB_CAP_PAIR_QUERY;

pub static PAIR_METHODS: StaticMethods<2> = StaticMethods([
    sb_method {
        name: c"dynamic_tree".as_ptr(),
        description: c"b2DynamicTree (2-D): proxies inserted one by one, then one Query per proxy".as_ptr(),
        order: 0,
        capabilities: PAIR_CAPS,
    },
    sb_method {
        name: c"dynamic_tree_rebuilt".as_ptr(),
        description: c"the same tree after b2DynamicTree_Rebuild(full): rebuilt top-down by binning, as the broad phase does for static proxies".as_ptr(),
        order: 0,
        capabilities: PAIR_CAPS,
    },
]);

struct Query<'a> {
    centers: &'a [f64],
    radii: &'a [f64],
    me: usize,
    sink: &'a mut PairSink,
}

unsafe extern "C" fn visit(_proxy: c_int, user_data: u64, context: *mut c_void) -> bool {
    let q = &mut *(context as *mut Query);
    let other = user_data as usize;
    if other <= q.me {
        return true; // each unordered pair once
    }
    q.sink.offer(q.centers, q.radii, 2, q.me, other)
}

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
    answer_pairs("box2d3", &PAIR_METHODS.0, method, n, dim, centers, radii, out, err, err_size, |q, sink| {
        let (c, r) = (q.centers, q.radii);
        let t0 = now_ns();
        let mut tree = b2DynamicTree_Create(n.max(16) as c_int);
        let (mut lo, mut hi) = ([0.0; 2], [0.0; 2]);
        let mut boxes = Vec::with_capacity(n);
        for i in 0..n {
            float_safe_box(c, r, 2, i, &mut lo, &mut hi);
            let aabb = b2AABB {
                lowerBound: b2Vec2 { x: lo[0] as f32, y: lo[1] as f32 },
                upperBound: b2Vec2 { x: hi[0] as f32, y: hi[1] as f32 },
            };
            b2DynamicTree_CreateProxy(&mut tree, aabb, 1, i as u64);
            boxes.push(aabb);
        }
        if q.method == "dynamic_tree_rebuilt" {
            b2DynamicTree_Rebuild(&mut tree, true);
        }
        let t1 = now_ns();
        for (i, aabb) in boxes.iter().enumerate() {
            let mut visitor = Query { centers: c, radii: r, me: i, sink: &mut *sink };
            b2DynamicTree_Query(&tree, *aabb, u64::MAX, Some(visit), &mut visitor as *mut Query as *mut c_void);
        }
        let t2 = now_ns();
        b2DynamicTree_Destroy(&mut tree);
        Ok((t1 - t0, t2 - t1))
    })
}
