//! Contact for the rigid-body methods (issue 24): the bodies' shapes, the
//! scene's planes, one material, and the scene settings that change a
//! contact's answer, each set explicitly (PhysX 5.1.3's default in
//! brackets; PxSceneDesc.h, PxMaterial.h, PxShape.h):
//!
//! - friction: PxFrictionType::ePATCH [the default]: per contact patch up to
//!   two friction anchors, each with two tangent rows clamped separately to
//!   mu times the patch's normal impulse (a per-row clamp, not a cone); the
//!   material flag eIMPROVED_PATCH_FRICTION [on in 5.1.3] halves each
//!   anchor's share when there are two, so the patch's friction is mu N and
//!   not 2 mu N. Static and dynamic friction both mu.
//! - combine rules: friction and restitution eAVERAGE [average]: one
//!   material on every shape, so the pair's mu and e are the scene's.
//! - restitution threshold: bounceThresholdVelocity 1e-6 m/s [0.2 x the
//!   tolerance speed, 10 m/s here: 2 m/s]; PxSceneDesc::isValid refuses 0.
//! - contact offset 1e-3 m a shape [0.02 m x the tolerance length, 1 m];
//!   rest offset 0 [0]: contacts are made within 2 mm and bodies rest
//!   touching. PGS makes those contacts speculative, as for the particles.
//! - penetration: recovered by the solver's position iterations
//!   (`substeps`, 4) with PhysX's bias; max depenetration velocity 1e18
//!   m/s [1e32], maxBiasCoefficient PX_MAX_F32 [the same]; PCM contact
//!   generation (eENABLE_PCM, the default); no stabilisation pass
//!   (eENABLE_STABILIZATION off, the default); CCD off [off].
//! - frictionOffsetThreshold 0.04 m and frictionCorrelationDistance 0.025 m
//!   [0.04 and 0.025 x the tolerance length]: set to those values.
//!
//! Shapes sit on the body frame (the centre of mass): a sphere, a box of
//! the scene's half extents, a capsule (PhysX's is along its x: a local
//! pose turns x onto the body's y). A body without a shape collides with
//! nothing. A scene plane n.x = offset is PxPlaneGeometry, the half-space
//! x <= 0 of its actor, posed by PxTransformFromPlaneEquation(n, -offset)
//! so the actor's x is n. Bodies meet the planes always and each other
//! under `contact.pairs` (the filter words of world.rs: its filter shader
//! is the only one a process may pass, physx-sys keeps the first).
use physx_sys::*;
use stepbench_abi::*;

use crate::bodies::{px_pose, px_vec};
use crate::world::{filter, PARTICLE as BODY, STATIC};

/// Each shape's contact offset (m).
pub const CONTACT_OFFSET: f32 = 1e-3;

/// PhysX's smallest restitution threshold this adapter can give (m/s).
pub const BOUNCE_THRESHOLD: f32 = 1e-6;

/// Whether a scene has contacts at all.
pub unsafe fn has_contacts(s: &sb_scene) -> bool {
    s.collider_count > 0 || s.contact.pairs != 0
}

/// The scene description's contact settings (see the module's head).
pub unsafe fn describe(desc: &mut PxSceneDesc) {
    enable_custom_filter_shader(desc, filter, 1);
    desc.frictionType = PxFrictionType::Patch;
    desc.bounceThresholdVelocity = BOUNCE_THRESHOLD;
    desc.frictionOffsetThreshold = 0.04;
    desc.frictionCorrelationDistance = 0.025;
    desc.maxBiasCoefficient = f32::MAX;
    desc.flags = PxSceneFlags::EnablePcm;
}

/// The scene's one material: mu static and dynamic, e, average combine,
/// improved patch friction.
pub unsafe fn material(physics: *mut PxPhysics, s: &sb_scene) -> Result<*mut PxMaterial, String> {
    let mu = s.contact.friction as f32;
    let material = PxPhysics_createMaterial_mut(physics, mu, mu, s.contact.restitution as f32);
    if material.is_null() {
        return Err(format!("physx: createMaterial failed: {}", crate::sdk::take_error().unwrap_or_default()));
    }
    PxMaterial_setFrictionCombineMode_mut(material, PxCombineMode::Average);
    PxMaterial_setRestitutionCombineMode_mut(material, PxCombineMode::Average);
    PxMaterial_setFlags_mut(material, PxMaterialFlags::ImprovedPatchFriction);
    Ok(material)
}

/// An exclusive shape of `geometry` at `pose` on `actor`, with the scene's
/// material, the offsets and the filter words (category, mask).
unsafe fn attach(
    physics: *mut PxPhysics,
    actor: *mut PxRigidActor,
    geometry: *const PxGeometry,
    pose: &PxTransform,
    material: *mut PxMaterial,
    category: u32,
    mask: u32,
) -> Result<(), String> {
    let shape = PxPhysics_createShape_mut(physics, geometry, material, true, PxShapeFlags::SimulationShape);
    if shape.is_null() {
        return Err(format!("physx: createShape failed: {}", crate::sdk::take_error().unwrap_or_default()));
    }
    PxShape_setLocalPose_mut(shape, pose);
    PxShape_setContactOffset_mut(shape, CONTACT_OFFSET);
    PxShape_setRestOffset_mut(shape, 0.0);
    PxShape_setSimulationFilterData_mut(shape, &PxFilterData_new_2(category, mask, 0, 0));
    PxRigidActor_attachShape_mut(actor, shape);
    PxShape_release_mut(shape); // the actor holds the one reference left
    Ok(())
}

/// Body `b`'s shape on its actor (nothing for SB_SHAPE_NONE). The shape
/// adds no mass: set_body's mass and inertia stay.
pub unsafe fn attach_body(physics: *mut PxPhysics, actor: *mut PxRigidActor, b: &sb_body, s: &sb_scene, material: *mut PxMaterial) -> Result<(), String> {
    let mask = if s.contact.pairs != 0 { BODY | STATIC } else { STATIC };
    let centre = px_pose([0.0; 3], [1.0, 0.0, 0.0, 0.0]);
    let sh = &b.shape;
    match sh.type_ {
        SB_SHAPE_SPHERE => {
            let g = PxSphereGeometry_new(sh.radius as f32);
            attach(physics, actor, &g as *const _ as *const PxGeometry, &centre, material, BODY, mask)
        }
        SB_SHAPE_BOX => {
            let h = sh.half_extents;
            let g = PxBoxGeometry_new(h[0] as f32, h[1] as f32, h[2] as f32);
            attach(physics, actor, &g as *const _ as *const PxGeometry, &centre, material, BODY, mask)
        }
        SB_SHAPE_CAPSULE => {
            // A turn of +90 degrees about z takes PhysX's capsule axis x onto y.
            let half = std::f64::consts::FRAC_1_SQRT_2;
            let along_y = px_pose([0.0; 3], [half, 0.0, 0.0, half]);
            let g = PxCapsuleGeometry_new(sh.radius as f32, sh.half_length as f32);
            attach(physics, actor, &g as *const _ as *const PxGeometry, &along_y, material, BODY, mask)
        }
        _ => Ok(()),
    }
}

/// The scene's planes as static actors in `scene` (the host refuses other
/// colliders by the methods' caps).
pub unsafe fn add_planes(physics: *mut PxPhysics, scene: *mut PxScene, s: &sb_scene, material: *mut PxMaterial, statics: &mut Vec<*mut PxRigidActor>) -> Result<(), String> {
    for c in colliders(s) {
        if c.type_ != SB_COLLIDER_PLANE {
            return Err("physx: the rigid-body methods collide with planes only".into());
        }
        let n = px_vec(c.normal);
        let pose = phys_PxTransformFromPlaneEquation(&PxPlane_new_1(n.x, n.y, n.z, -c.offset as f32));
        let actor = PxPhysics_createRigidStatic_mut(physics, &pose) as *mut PxRigidActor;
        statics.push(actor);
        let plane = PxPlaneGeometry_new();
        let identity = px_pose([0.0; 3], [1.0, 0.0, 0.0, 0.0]);
        attach(physics, actor, &plane as *const _ as *const PxGeometry, &identity, material, STATIC, BODY)?;
        PxScene_addActor_mut(scene, actor as *mut PxActor, std::ptr::null());
    }
    Ok(())
}
