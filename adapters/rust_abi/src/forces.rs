//! The scene's spring and drag forces, operation for operation as the core
//! computes them (core/src/spring.c, and adapters/common's C twin), for the
//! `forces` methods, which apply them to the engine's bodies before each
//! step; and the forces left when the engine's own joints are the springs.

use crate::scene::{particles, sb_scene, sb_spring, springs};

/// The spring force on particle a (b gets its negative), the core's
/// `sb_spring_force` (core/src/spring.c) operation for operation:
/// F_a = -(k (|d| - rest) + c (v_a - v_b) . d/|d|) d/|d|, d = x_a - x_b;
/// with rest = 0 and no damping the linear -k d.
pub fn spring_force(sp: &sb_spring, dim: usize, xa: &[f64], xb: &[f64], va: &[f64], vb: &[f64]) -> [f64; 3] {
    let mut d = [0.0; 3];
    for i in 0..dim {
        d[i] = xa[i] - xb[i];
    }
    let mut dd = 0.0;
    for i in 0..dim {
        dd += d[i] * d[i];
    }
    let l = dd.sqrt();
    let mut f = [0.0; 3];
    if sp.rest == 0.0 && sp.damping == 0.0 {
        for i in 0..dim {
            f[i] = -sp.k * d[i];
        }
        return f;
    }
    if !(l > 0.0) {
        return f;
    }
    let mut w_dot_u = 0.0;
    if sp.damping != 0.0 {
        for i in 0..dim {
            w_dot_u += (va[i] - vb[i]) * d[i];
        }
        w_dot_u /= l;
    }
    let magnitude = sp.k * (l - sp.rest) + sp.damping * w_dot_u;
    for i in 0..dim {
        f[i] = -magnitude * d[i] / l;
    }
    f
}

/// Drag and spring forces on every particle (`dim` numbers each), the
/// core's and adapters/common's `sb_adapter_scene_forces`: pinned particles
/// get none.
///
/// # Safety
/// As for [`particles`].
pub unsafe fn scene_forces(scene: &sb_scene, x: &[f64], v: &[f64], force: &mut [f64]) {
    let dim = scene.dim as usize;
    let ps = particles(scene);
    force.iter_mut().for_each(|f| *f = 0.0);
    if scene.drag > 0.0 {
        for (i, p) in ps.iter().enumerate() {
            if p.fixed == 0 {
                for d in 0..dim {
                    force[i * dim + d] = -scene.drag * v[i * dim + d];
                }
            }
        }
    }
    for sp in springs(scene) {
        let (a, b) = (sp.a as usize, sp.b as usize);
        let f = spring_force(sp, dim, &x[a * dim..], &x[b * dim..], &v[a * dim..], &v[b * dim..]);
        for d in 0..dim {
            if ps[a].fixed == 0 {
                force[a * dim + d] += f[d];
            }
            if ps[b].fixed == 0 {
                force[b * dim + d] -= f[d];
            }
        }
    }
}

/// The forces an adapter applies this step: springs and drag (`forces`
/// methods: `scene_forces`), or drag alone when the engine's own joints are
/// the springs. Pinned particles get none.
///
/// # Safety
/// As for [`particles`].
pub unsafe fn adapter_forces(scene: &sb_scene, native_springs: bool, x: &[f64], v: &[f64], force: &mut [f64]) {
    if !native_springs {
        scene_forces(scene, x, v, force);
        return;
    }
    let dim = scene.dim as usize;
    let ps = particles(scene);
    for (i, f) in force.iter_mut().enumerate() {
        *f = if ps[i / dim].fixed != 0 { 0.0 } else { -scene.drag * v[i] };
    }
}

/// Does this step need the adapter's forces at all?
pub fn needs_adapter_forces(scene: &sb_scene, native_springs: bool) -> bool {
    scene.drag > 0.0 || (!native_springs && scene.spring_count > 0)
}
