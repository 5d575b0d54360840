//! What a scene needs of an engine, the Rust twin of `sb_scene_needs`
//! (core/src/scene.c), and a plugin's refusal, with the reason, of a scene
//! it cannot express: so a plugin refuses exactly what the host would skip.

use crate::plugin::{
    sb_status, SB_CAP_BOX_COLLIDER, SB_CAP_DIM2, SB_CAP_DIM3, SB_CAP_DRAG, SB_CAP_FRICTION, SB_CAP_NAMES, SB_CAP_PINNED,
    SB_CAP_PLANE, SB_CAP_RESTITUTION, SB_CAP_SPHERE_COLLIDER, SB_CAP_SPHERE_CONTACTS, SB_CAP_SPRINGS,
    SB_CAP_SPRING_DAMPING, SB_ERR_UNSUPPORTED, SB_CAP_RIGID_BODIES, SB_CAP_HINGE_JOINTS, SB_CAP_BALL_JOINTS,
};
use crate::scene::{
    bodies, colliders, joints, particles, sb_scene, springs, SB_COLLIDER_PLANE, SB_COLLIDER_SPHERE, SB_JOINT_HINGE,
};

/// What a scene needs of an engine: the Rust twin of `sb_scene_needs`
/// (core/src/scene.c), so a plugin refuses exactly what the host would skip.
///
/// # Safety
/// As for [`particles`].
pub unsafe fn scene_needs(scene: &sb_scene) -> u64 {
    let mut needs = if scene.dim == 2 { SB_CAP_DIM2 } else { SB_CAP_DIM3 };
    if particles(scene).iter().any(|p| p.fixed != 0) {
        needs |= SB_CAP_PINNED;
    }
    if scene.spring_count > 0 {
        needs |= SB_CAP_SPRINGS;
    }
    if springs(scene).iter().any(|s| s.damping > 0.0) {
        needs |= SB_CAP_SPRING_DAMPING;
    }
    if scene.drag > 0.0 {
        needs |= SB_CAP_DRAG;
    }
    for c in colliders(scene) {
        needs |= match c.type_ {
            SB_COLLIDER_PLANE => SB_CAP_PLANE,
            SB_COLLIDER_SPHERE => SB_CAP_SPHERE_COLLIDER,
            _ => SB_CAP_BOX_COLLIDER,
        };
    }
    let contacts = scene.collider_count > 0 || scene.contact.pairs != 0;
    if scene.contact.pairs != 0 {
        needs |= SB_CAP_SPHERE_CONTACTS;
    }
    if contacts && scene.contact.restitution > 0.0 {
        needs |= SB_CAP_RESTITUTION;
    }
    if contacts && scene.contact.friction > 0.0 {
        needs |= SB_CAP_FRICTION;
    }
    if !bodies(scene).is_empty() {
        needs |= SB_CAP_RIGID_BODIES;
    }
    for j in joints(scene) {
        needs |= if j.type_ == SB_JOINT_HINGE { SB_CAP_HINGE_JOINTS } else { SB_CAP_BALL_JOINTS };
    }
    needs
}

/// The names of the bits set in `caps`, comma-separated.
pub fn capability_names(caps: u64) -> String {
    SB_CAP_NAMES.iter().enumerate().filter(|(i, _)| caps & (1 << i) != 0).map(|(_, n)| *n).collect::<Vec<_>>().join(", ")
}

/// Refuses, with SB_ERR_UNSUPPORTED and a message, a scene that needs a
/// capability outside `caps`, or, in a scene with contacts, what a plugin
/// whose particles are solid `shape`s (a "ball collider", a "circle shape")
/// cannot be: a point particle, or particles inside a sphere collider.
///
/// # Safety
/// As for [`particles`].
pub unsafe fn refuse_inexpressible(engine: &str, scene: &sb_scene, caps: u64, shape: &str) -> Result<(), (sb_status, String)> {
    let lacking = scene_needs(scene) & !caps;
    if lacking != 0 {
        return Err((SB_ERR_UNSUPPORTED, format!("{engine}: cannot express: {}", capability_names(lacking))));
    }
    if scene.collider_count == 0 && scene.contact.pairs == 0 {
        return Ok(());
    }
    if let Some(i) = particles(scene).iter().position(|p| p.radius <= 0.0) {
        let why = format!("{engine}: particle {i} is a point (radius 0); a contact scene needs {shape}s");
        return Err((SB_ERR_UNSUPPORTED, why));
    }
    if let Some(i) = colliders(scene).iter().position(|c| c.type_ == SB_COLLIDER_SPHERE && c.inside != 0) {
        let why = format!("{engine}: colliders[{i}]: particles inside a sphere (a {shape} is solid)");
        return Err((SB_ERR_UNSUPPORTED, why));
    }
    Ok(())
}
