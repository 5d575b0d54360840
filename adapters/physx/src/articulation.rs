//! The `articulation` method: the scene's bodies and joints as reduced-
//! coordinate trees (PxArticulationReducedCoordinate, Featherstone's
//! articulated-body algorithm).
//!
//! The trees are found from the joints, not from their a/b order: a walk
//! from the world takes every body a world joint reaches, breadth first,
//! into one fixed-base articulation whose root is a dummy link at the
//! world origin (1 kg, unit inertia; FixBase: it never moves); every body left
//! starts a floating articulation of its own (the lowest index its root,
//! a free root link: six dof). A joint reaching a body already in the tree
//! closes a loop, which a tree cannot hold: refused.
//!
//! Each link is a PxArticulationLink posed at its body frame with the mass
//! properties of bodies.rs; its inbound joint is eREVOLUTE (twist, about
//! the joint frame's x = the hinge axis, free) or eSPHERICAL (twist and both
//! swings free), the joint frames built as for the maximal joints. The
//! initial state: the root's pose and world velocities, each joint's
//! position 0 and velocity the child's angular velocity relative to its
//! parent in the joint frame, then updateKinematic(velocity) sets the links'.
//!
//! Contacts: each link carries its body's shape (contacts.rs), as a
//! PxRigidDynamic would; PhysX filters a link's contacts with its parent
//! and child. A free body is a one-link articulation: its contacts are
//! solved through the articulation's response (the slide's acceleration
//! within 5e-6 m/s^2 of the maximal method's, tests/rigid/test_rigid_physx.cpp).
//!
//! Gyroscopic term: always on, explicit: the articulation's bias force
//! (DyFeatherstoneArticulation.cpp, computeZ) holds w x I w at the step's
//! start; eENABLE_GYROSCOPIC_FORCES is not used by articulations.
//! Defaults made explicit [PhysX's, ScBodyCore.cpp, DyArticulationJointCore.h]:
//! link damping 0 [0.05 linear and angular], link speed caps 1e18 [50 rad/s,
//! 100 m/s], joint friction 0 [0.05], joint max velocity 1e18 [100 rad/s],
//! sleep and stabilisation thresholds 0, wake counter 1e18 s [0.4 s].
//!
//! A spherical joint's position is a rotation vector (DyFeatherstone-
//! Articulation.cpp: "Spherical joints do not support quaternion double
//! cover cases/wide angles"): heavy_top, spinning at 100 rad/s on its ball,
//! diverges at dt 1e-3 (E x 4e11 in 5 s) and holds E to 2e-3 at 1e-4.
use std::collections::VecDeque;
use std::ptr::null_mut;

use physx_sys::*;
use stepbench_abi::*;

use crate::bodies::{joint_frame, px_pose, px_vec, qconj, qrotate, set_body, Rigid, RigidSettings, NO_CAP};

/// Where a body sits in its tree: its parent (None: the world or a free
/// root) and the joint that joins them.
#[derive(Clone, Copy)]
struct Place {
    parent: Option<usize>,
    joint: Option<usize>,
}

/// The bodies of one tree in breadth-first order (parents first), each
/// with its place; `fixed` when the tree hangs from the world.
struct Tree {
    fixed: bool,
    order: Vec<(usize, Place)>,
}

/// The trees of the scene's joints, or the joint that closes a loop.
fn trees(n: usize, js: &[sb_joint]) -> Result<Vec<Tree>, String> {
    let mut placed = vec![false; n];
    let mut used = vec![false; js.len()];
    let mut out = Vec::new();
    // The world's tree first, then each free body left, lowest index first.
    let roots = std::iter::once(None).chain((0..n).map(Some));
    for root in roots {
        if let Some(r) = root {
            if placed[r] {
                continue;
            }
            placed[r] = true;
        }
        let mut tree = Tree { fixed: root.is_none(), order: Vec::new() };
        if let Some(r) = root {
            tree.order.push((r, Place { parent: None, joint: None }));
        }
        let mut queue: VecDeque<Option<usize>> = VecDeque::from([root]);
        while let Some(u) = queue.pop_front() {
            let here = u.map(|i| i as u32).unwrap_or(SB_WORLD);
            for (k, j) in js.iter().enumerate() {
                if used[k] || (j.a != here && j.b != here) {
                    continue;
                }
                used[k] = true;
                let other = if j.a == here { j.b } else { j.a };
                if other == SB_WORLD || placed[other as usize] {
                    let name = |b: u32| if b == SB_WORLD { "the world".to_string() } else { format!("body {b}") };
                    return Err(format!(
                        "physx: articulation: joints[{k}] ({} to {}) closes a loop; a reduced-coordinate tree cannot hold it",
                        name(j.a),
                        name(j.b)
                    ));
                }
                let v = other as usize;
                placed[v] = true;
                tree.order.push((v, Place { parent: u, joint: Some(k) }));
                queue.push_back(Some(v));
            }
        }
        if !tree.order.is_empty() {
            out.push(tree);
        }
    }
    Ok(out)
}

/// The articulations of the scene into `world`.
///
/// # Safety
/// `world.scene_ptr` is alive; the SDK's lock is held.
pub unsafe fn populate(world: &mut Rigid, physics: *mut PxPhysics, settings: RigidSettings) -> Result<(), String> {
    let s = &*world.scene_ptr;
    let all = bodies(s);
    let js = joints(s);
    let forest = trees(all.len(), js)?;
    world.bodies = vec![null_mut(); all.len()];
    for tree in &forest {
        let art = PxPhysics_createArticulationReducedCoordinate_mut(physics);
        if art.is_null() {
            return Err(format!("physx: createArticulationReducedCoordinate failed: {}", crate::sdk::take_error().unwrap_or_default()));
        }
        world.articulations.push(art);
        PxArticulationReducedCoordinate_setSolverIterationCounts_mut(art, settings.position_iterations, settings.velocity_iterations);
        PxArticulationReducedCoordinate_setSleepThreshold_mut(art, 0.0);
        PxArticulationReducedCoordinate_setStabilizationThreshold_mut(art, 0.0);
        PxArticulationReducedCoordinate_setMaxCOMLinearVelocity_mut(art, NO_CAP);
        PxArticulationReducedCoordinate_setMaxCOMAngularVelocity_mut(art, NO_CAP);
        let mut links: Vec<(usize, *mut PxArticulationLink)> = Vec::new();
        let dummy = if tree.fixed {
            PxArticulationReducedCoordinate_setArticulationFlag_mut(art, PxArticulationFlag::FixBase, true);
            let base = PxArticulationReducedCoordinate_createLink_mut(art, null_mut(), &px_pose([0.0; 3], [1.0, 0.0, 0.0, 0.0]));
            let rigid = base as *mut PxRigidBody;
            PxRigidBody_setMass_mut(rigid, 1.0);
            PxRigidBody_setMassSpaceInertiaTensor_mut(rigid, &PxVec3 { x: 1.0, y: 1.0, z: 1.0 });
            Some(base)
        } else {
            None
        };
        for &(i, place) in &tree.order {
            let b = &all[i];
            let parent_link = match place.parent {
                Some(p) => links.iter().find(|(k, _)| *k == p).map(|(_, l)| *l).expect("parents come first"),
                None => dummy.unwrap_or(null_mut()),
            };
            let link = PxArticulationReducedCoordinate_createLink_mut(art, parent_link, &px_pose(b.x, b.q));
            if link.is_null() {
                return Err(format!("physx: articulation: body {i}: createLink failed: {}", crate::sdk::take_error().unwrap_or_default()));
            }
            set_body(link as *mut PxRigidBody, b);
            if !world.material.is_null() {
                crate::contacts::attach_body(physics, link as *mut PxRigidActor, b, s, world.material)?;
            }
            links.push((i, link));
            world.bodies[i] = link as *mut PxRigidBody;
            if let Some(k) = place.joint {
                let j = &js[k];
                let joint = PxArticulationLink_getInboundJoint(link);
                let parent_body = place.parent.map(|p| &all[p]);
                PxArticulationJointReducedCoordinate_setParentPose_mut(joint, &joint_frame(j, parent_body));
                PxArticulationJointReducedCoordinate_setChildPose_mut(joint, &joint_frame(j, Some(b)));
                PxArticulationJointReducedCoordinate_setFrictionCoefficient_mut(joint, 0.0);
                PxArticulationJointReducedCoordinate_setMaxJointVelocity_mut(joint, NO_CAP);
                if j.type_ == SB_JOINT_HINGE {
                    PxArticulationJointReducedCoordinate_setJointType_mut(joint, PxArticulationJointType::Revolute);
                    PxArticulationJointReducedCoordinate_setMotion_mut(joint, PxArticulationAxis::Twist, PxArticulationMotion::Free);
                } else {
                    PxArticulationJointReducedCoordinate_setJointType_mut(joint, PxArticulationJointType::Spherical);
                    for axis in [PxArticulationAxis::Twist, PxArticulationAxis::Swing1, PxArticulationAxis::Swing2] {
                        PxArticulationJointReducedCoordinate_setMotion_mut(joint, axis, PxArticulationMotion::Free);
                    }
                }
            }
        }
        if !PxScene_addArticulation_mut(world.scene, art) {
            return Err(format!("physx: addArticulation failed: {}", crate::sdk::take_error().unwrap_or_default()));
        }
        PxArticulationReducedCoordinate_setWakeCounter_mut(art, NO_CAP);
        // The initial velocities: the free root's, then each joint's.
        if !tree.fixed {
            let b = &all[tree.order[0].0];
            PxArticulationReducedCoordinate_setRootLinearVelocity_mut(art, &px_vec(b.v), false);
            PxArticulationReducedCoordinate_setRootAngularVelocity_mut(art, &px_vec(b.omega), false);
        }
        for &(i, place) in &tree.order {
            let Some(k) = place.joint else { continue };
            let j = &js[k];
            let b = &all[i];
            let wp = place.parent.map(|p| all[p].omega).unwrap_or([0.0; 3]);
            let rel = [b.omega[0] - wp[0], b.omega[1] - wp[1], b.omega[2] - wp[2]];
            let joint = PxArticulationLink_getInboundJoint(world.bodies[i] as *mut PxArticulationLink);
            // The joint frame's axes in the world at t = 0 (both sides' frames coincide there).
            let frame = if j.type_ == SB_JOINT_HINGE { crate::bodies::x_onto(j.axis) } else { [1.0, 0.0, 0.0, 0.0] };
            let local = qrotate(qconj(frame), rel);
            if j.type_ == SB_JOINT_HINGE {
                PxArticulationJointReducedCoordinate_setJointVelocity_mut(joint, PxArticulationAxis::Twist, local[0] as f32);
            } else {
                let axes = [PxArticulationAxis::Twist, PxArticulationAxis::Swing1, PxArticulationAxis::Swing2];
                for (axis, w) in axes.into_iter().zip(local) {
                    PxArticulationJointReducedCoordinate_setJointVelocity_mut(joint, axis, w as f32);
                }
            }
        }
        PxArticulationReducedCoordinate_updateKinematic_mut(art, PxArticulationKinematicFlags::Position | PxArticulationKinematicFlags::Velocity);
    }
    Ok(())
}
