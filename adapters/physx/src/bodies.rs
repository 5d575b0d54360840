//! A stepbench scene of rigid bodies and joints as a PhysX scene (issue 23).
//!
//! Bodies: a body's frame has its origin at its centre of mass, so the
//! PhysX actor is posed at the body frame (x, q), its mass frame
//! (setCMassLocalPose) has origin 0 and rotation `inertia_frame`, and
//! setMassSpaceInertiaTensor takes the principal moments. getGlobalPose is
//! then the body frame, getLinearVelocity the centre of mass's velocity and
//! getAngularVelocity the world-frame omega: the scene's frames, read back
//! as they are. In a scene with planes or `contact.pairs` each body gets
//! its shape and collides (contacts.rs, with every contact setting);
//! otherwise it has none.
//!
//! Defaults made explicit (PhysX's in brackets): linear and angular damping
//! 0 [0, 0.05], max angular and linear velocity 1e18 [100 rad/s, 1e16 m/s],
//! sleep and stabilisation thresholds 0 [5e-5 and 1e-5 energy per unit
//! mass, x the tolerance speed squared] with the wake counter at 1e18 s
//! [0.4 s]: never asleep. Position and velocity iterations `substeps=N` and
//! `velocity_iterations=N` [4 and 1]; the solver `solver=pgs|tgs` [PGS].
//!
//! Integration (DyRigidBodyToSolverBody.cpp, DySolverBody.h): v += h (g +
//! F/m), then the joints' impulses, then x += h v and q <- exp(h w / 2) q
//! (the exponential map, renormalised): semi-implicit Euler in float. The
//! gyroscopic term is off by default; `gyro_on` raises
//! eENABLE_GYROSCOPIC_FORCES, an explicit step on the body-frame angular
//! momentum, L' = L - h w x L, rescaled to keep |L| (as Jolt's).
//! `solver=tgs` changes even a free body's answer (tumbling_box, gyro_off:
//! E x 1.0085 in 10 s against 1 - 1e-9 under PGS) while it keeps a
//! pendulum's energy that PGS's joint projection loses (E x 0.823 in 10 s
//! at dt 1e-3 under PGS, 1.000855 under TGS).
use std::ptr::null_mut;

use physx_sys::*;
use stepbench_abi::*;

use crate::sdk::take_error;

/// What the rigid-body methods set.
#[derive(Clone, Copy)]
pub struct RigidSettings {
    /// Maximal coordinates (PxRigidDynamic + PxRevoluteJoint /
    /// PxSphericalJoint) or reduced (PxArticulationReducedCoordinate).
    pub articulation: bool,
    /// eENABLE_GYROSCOPIC_FORCES on the bodies (maximal coordinates only).
    pub gyroscopic: bool,
    pub solver: PxSolverType,
    pub position_iterations: u32,
    pub velocity_iterations: u32,
    /// Threads that run the scene's tasks: 1, the caller's (the SDK's
    /// dispatcher has no workers); n > 1, a dispatcher of n workers of the
    /// scene's own (the caller waits in fetchResults).
    pub threads: u32,
}

/// A speed no scene reaches: PhysX's caps lifted (its square is still a float).
pub const NO_CAP: f32 = 1e18;

/// (w, x, y, z) quaternion product a b.
pub fn qmul(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

pub fn qconj(q: [f64; 4]) -> [f64; 4] {
    [q[0], -q[1], -q[2], -q[3]]
}

/// v turned by the unit quaternion q.
pub fn qrotate(q: [f64; 4], v: [f64; 3]) -> [f64; 3] {
    let r = qmul(qmul(q, [0.0, v[0], v[1], v[2]]), qconj(q));
    [r[1], r[2], r[3]]
}

/// The shortest turn taking the x axis onto the unit vector a (PhysX's
/// revolute joint and an articulation's twist turn about their frame's x).
pub fn x_onto(a: [f64; 3]) -> [f64; 4] {
    // q = (1 + x.a, x cross a) normalised; x cross a = (0, -a_z, a_y).
    let w = 1.0 + a[0];
    if w < 1e-12 {
        return [0.0, 0.0, 1.0, 0.0]; // a = -x: half a turn about y
    }
    let n = (w * w + a[2] * a[2] + a[1] * a[1]).sqrt();
    [w / n, 0.0, -a[2] / n, a[1] / n]
}

pub fn px_quat(q: [f64; 4]) -> PxQuat {
    PxQuat { x: q[1] as f32, y: q[2] as f32, z: q[3] as f32, w: q[0] as f32 }
}

pub fn px_vec(v: [f64; 3]) -> PxVec3 {
    PxVec3 { x: v[0] as f32, y: v[1] as f32, z: v[2] as f32 }
}

pub fn px_pose(p: [f64; 3], q: [f64; 4]) -> PxTransform {
    PxTransform { q: px_quat(q), p: px_vec(p) }
}

/// A joint's frame (origin at the anchor, x along the hinge axis; any
/// orientation for a ball) in the frame of a body at (x, q): the body keeps
/// the anchor's and the axis's place in its own frame. The world when
/// `body` is None.
pub fn joint_frame(joint: &sb_joint, body: Option<&sb_body>) -> PxTransform {
    let turn = if joint.type_ == SB_JOINT_HINGE { x_onto(joint.axis) } else { [1.0, 0.0, 0.0, 0.0] };
    match body {
        None => px_pose(joint.anchor, turn),
        Some(b) => {
            let inv = qconj(b.q);
            let r = [joint.anchor[0] - b.x[0], joint.anchor[1] - b.x[1], joint.anchor[2] - b.x[2]];
            px_pose(qrotate(inv, r), qmul(inv, turn))
        }
    }
}

/// Mass, inertia, mass frame, no damping, no caps, never asleep: what every
/// body and articulation link gets.
pub unsafe fn set_body(rigid: *mut PxRigidBody, b: &sb_body) {
    PxRigidBody_setMass_mut(rigid, b.mass as f32);
    PxRigidBody_setMassSpaceInertiaTensor_mut(rigid, &px_vec(b.inertia));
    PxRigidBody_setCMassLocalPose_mut(rigid, &px_pose([0.0; 3], b.inertia_frame));
    PxRigidBody_setLinearDamping_mut(rigid, 0.0);
    PxRigidBody_setAngularDamping_mut(rigid, 0.0);
    PxRigidBody_setMaxLinearVelocity_mut(rigid, NO_CAP);
    PxRigidBody_setMaxAngularVelocity_mut(rigid, NO_CAP);
    PxRigidBody_setMaxDepenetrationVelocity_mut(rigid, NO_CAP);
}

/// The scene's bodies in PhysX, in either coordinates.
pub struct Rigid {
    pub scene: *mut PxScene,
    /// Per scene body: its actor (a PxRigidDynamic or a PxArticulationLink).
    pub bodies: Vec<*mut PxRigidBody>,
    /// Maximal coordinates: the dynamics and joints to release.
    pub dynamics: Vec<*mut PxRigidActor>,
    pub joints: Vec<*mut PxJoint>,
    /// Reduced coordinates: each tree.
    pub articulations: Vec<*mut PxArticulationReducedCoordinate>,
    /// Contact scenes: the planes' static actors and the one material
    /// (null without contacts).
    pub statics: Vec<*mut PxRigidActor>,
    pub material: *mut PxMaterial,
    pub scene_ptr: *const sb_scene,
    /// threads > 1: the scene's own dispatcher (null: the SDK's).
    pub dispatcher: *mut PxDefaultCpuDispatcher,
}

/// Refuses what the rigid-body methods do not simulate beside bodies:
/// particles and springs (asked before the caps, whose contact checks are
/// about particles).
pub unsafe fn refuse_particles(s: &sb_scene) -> Result<(), String> {
    if s.body_count > 0 && (s.particle_count > 0 || s.spring_count > 0) {
        return Err(format!(
            "physx: bodies beside particles or springs ({} particles, {} springs): the rigid-body methods simulate bodies, joints and their contacts alone",
            s.particle_count, s.spring_count
        ));
    }
    Ok(())
}

/// Refuses a body scene the rigid-body methods cannot hold: a planar one.
pub unsafe fn refuse_mix(s: &sb_scene) -> Result<(), String> {
    if s.dim != 3 {
        return Err("physx: rigid bodies are 3-D here (PhysX has no planar bodies)".into());
    }
    Ok(())
}

impl Rigid {
    /// The scene's bodies and joints in a new PhysX scene, under the SDK's lock.
    ///
    /// # Safety
    /// `scene` stays alive and unchanged until the world is dropped.
    pub unsafe fn new(scene: *const sb_scene, settings: RigidSettings) -> Result<Rigid, String> {
        let (world, made) = {
            let guard = crate::sdk::sdk()?;
            let sdk = guard.as_ref().expect("created by sdk()");
            let s = &*scene;
            let mut desc = PxSceneDesc_new(PxPhysics_getTolerancesScale(sdk.physics));
            desc.gravity = px_vec(s.gravity);
            let dispatcher = if settings.threads > 1 {
                phys_PxDefaultCpuDispatcherCreate(settings.threads, null_mut(), PxDefaultCpuDispatcherWaitForWorkMode::WaitForWork, 0)
            } else {
                null_mut()
            };
            desc.cpuDispatcher = (if dispatcher.is_null() { sdk.dispatcher } else { dispatcher }) as *mut PxCpuDispatcher;
            desc.filterShader = get_default_simulation_filter_shader();
            desc.solverType = settings.solver;
            let contacts = crate::contacts::has_contacts(s);
            if contacts {
                crate::contacts::describe(&mut desc);
            }
            let px_scene = PxPhysics_createScene_mut(sdk.physics, &desc);
            if px_scene.is_null() {
                if !dispatcher.is_null() {
                    PxDefaultCpuDispatcher_release_mut(dispatcher);
                }
                return Err(format!("physx: createScene failed: {}", take_error().unwrap_or_default()));
            }
            let mut world = Rigid {
                scene: px_scene,
                bodies: Vec::new(),
                dynamics: Vec::new(),
                joints: Vec::new(),
                articulations: Vec::new(),
                statics: Vec::new(),
                material: null_mut(),
                scene_ptr: scene,
                dispatcher,
            };
            let made = if contacts {
                crate::contacts::material(sdk.physics, s).and_then(|m| {
                    world.material = m;
                    crate::contacts::add_planes(sdk.physics, px_scene, s, m, &mut world.statics)
                })
            } else {
                Ok(())
            };
            let made = made.and_then(|()| if settings.articulation {
                crate::articulation::populate(&mut world, sdk.physics, settings)
            } else {
                world.populate_maximal(sdk.physics, settings)
            });
            let made = made.and_then(|()| match take_error() {
                Some(why) => Err(format!("physx: {why}")),
                None => Ok(()),
            });
            (world, made)
        };
        made.map(|()| world)
    }

    /// PxRigidDynamics and, for the joints, PxRevoluteJoint (turns about
    /// its frames' x: each frame's x is the hinge axis) and
    /// PxSphericalJoint, actor0 the parent (b; NULL for the world), actor1
    /// the child (a). Each joint is solved by PhysX's iterative solver
    /// (PGS/TGS: velocity impulses, position error fed back by the
    /// solver's bias): drift is the engine's.
    unsafe fn populate_maximal(&mut self, physics: *mut PxPhysics, settings: RigidSettings) -> Result<(), String> {
        let s = &*self.scene_ptr;
        for b in bodies(s) {
            let body = PxPhysics_createRigidDynamic_mut(physics, &px_pose(b.x, b.q));
            let rigid = body as *mut PxRigidBody;
            set_body(rigid, b);
            if !self.material.is_null() {
                crate::contacts::attach_body(physics, body as *mut PxRigidActor, b, s, self.material)?;
            }
            PxRigidBody_setRigidBodyFlag_mut(rigid, PxRigidBodyFlag::EnableGyroscopicForces, settings.gyroscopic);
            PxRigidDynamic_setSleepThreshold_mut(body, 0.0);
            PxRigidDynamic_setStabilizationThreshold_mut(body, 0.0);
            PxRigidDynamic_setSolverIterationCounts_mut(body, settings.position_iterations, settings.velocity_iterations);
            PxRigidDynamic_setLinearVelocity_mut(body, &px_vec(b.v), false);
            PxRigidDynamic_setAngularVelocity_mut(body, &px_vec(b.omega), false);
            PxRigidDynamic_setWakeCounter_mut(body, NO_CAP);
            PxScene_addActor_mut(self.scene, body as *mut PxActor, std::ptr::null());
            self.bodies.push(rigid);
            self.dynamics.push(body as *mut PxRigidActor);
        }
        let all = bodies(s);
        for (i, j) in joints(s).iter().enumerate() {
            let child = &all[j.a as usize];
            let parent = if j.b == SB_WORLD { None } else { Some(&all[j.b as usize]) };
            let actor0 = if j.b == SB_WORLD { null_mut() } else { self.dynamics[j.b as usize] };
            let actor1 = self.dynamics[j.a as usize];
            let (frame0, frame1) = (joint_frame(j, parent), joint_frame(j, Some(child)));
            let joint = if j.type_ == SB_JOINT_HINGE {
                phys_PxRevoluteJointCreate(physics, actor0, &frame0, actor1, &frame1) as *mut PxJoint
            } else {
                phys_PxSphericalJointCreate(physics, actor0, &frame0, actor1, &frame1) as *mut PxJoint
            };
            if joint.is_null() {
                let why = take_error().unwrap_or_default();
                return Err(format!("physx: joints[{i}]: creating the joint failed: {why}"));
            }
            self.joints.push(joint);
        }
        Ok(())
    }

    /// One simulate(h).
    ///
    /// # Safety
    /// The scene given to `new` is alive.
    pub unsafe fn step(&mut self, h: f64) -> Result<(), String> {
        PxScene_simulate_mut(self.scene, h as f32, null_mut(), null_mut(), 0, true);
        let mut error = 0u32;
        PxScene_fetchResults_mut(self.scene, true, &mut error);
        if let Some(why) = take_error() {
            return Err(format!("physx: {why} (a step of {h} s)"));
        }
        for body in &self.bodies {
            let t = PxRigidActor_getGlobalPose(*body as *const PxRigidActor);
            let w = PxRigidBody_getAngularVelocity(*body);
            let v = PxRigidBody_getLinearVelocity(*body);
            if ![t.p.x, t.p.y, t.p.z, t.q.w, v.x, v.y, v.z, w.x, w.y, w.z].iter().all(|c| c.is_finite()) {
                return Err(format!("physx: the state left float's range after a step of {h} s"));
            }
        }
        Ok(())
    }

    /// Every body's state in the scene's frames (see the module's head).
    pub unsafe fn read_bodies(&self, out: &mut [sb_body_state]) {
        for (body, st) in self.bodies.iter().zip(out.iter_mut()) {
            let t = PxRigidActor_getGlobalPose(*body as *const PxRigidActor);
            let v = PxRigidBody_getLinearVelocity(*body);
            let w = PxRigidBody_getAngularVelocity(*body);
            st.x = [t.p.x as f64, t.p.y as f64, t.p.z as f64];
            st.q = [t.q.w as f64, t.q.x as f64, t.q.y as f64, t.q.z as f64];
            st.v = [v.x as f64, v.y as f64, v.z as f64];
            st.omega = [w.x as f64, w.y as f64, w.z as f64];
        }
    }

    /// The particle read-back of a scene without particles: nothing.
    pub fn dof(&self) -> usize {
        0
    }
}

impl Drop for Rigid {
    /// Releases everything, under the SDK's lock: joints, then the actors
    /// they join, then the articulations (with their links), then the scene.
    fn drop(&mut self) {
        let _lock = crate::sdk::lock();
        unsafe {
            for joint in self.joints.drain(..) {
                PxJoint_release_mut(joint);
            }
            for actor in self.dynamics.drain(..) {
                PxRigidActor_release_mut(actor);
            }
            for articulation in self.articulations.drain(..) {
                PxArticulationReducedCoordinate_release_mut(articulation);
            }
            for actor in self.statics.drain(..) {
                PxRigidActor_release_mut(actor);
            }
            PxScene_release_mut(self.scene);
            if !self.dispatcher.is_null() {
                PxDefaultCpuDispatcher_release_mut(self.dispatcher); // after the scene that used it
            }
            if !self.material.is_null() {
                PxRefCounted_release_mut(self.material as *mut PxRefCounted);
            }
        }
    }
}
