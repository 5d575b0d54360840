//! One stepbench scene as a PhysX scene.
//!
//! A particle is a PxRigidDynamic without shapes (unless the scene has
//! contacts) whose mass is set directly (setMass; a unit inertia, never
//! used: rotations are locked), no damping (PhysX's angular default is
//! 0.05), no speed caps, sleep and stabilisation thresholds 0 (never
//! asleep). A pinned particle is a PxRigidStatic. 2-D scenes lie in the
//! x-y plane with z locked. PhysX is 3-D and single precision.
//!
//! One simulate(h) per step. The solver (PGS, PhysX's default, or TGS)
//! integrates each body as v += h (g + F/m), x += h v: symplectic Euler in
//! float. `substeps=N` sets the bodies' position iterations: under TGS each
//! is a substep of h/N for the joints and contacts (forces still enter the
//! velocity once per step); under PGS they are iterations of one step.
//!
//! Springs: `forces` applies them (the core's formula) with drag as forces
//! each step; `distance_joint` makes each a PxDistanceJoint with minimum =
//! maximum = rest length, its spring flag, stiffness k, damping c and
//! tolerance 0 (the default 0.025 m is a dead band in which the spring does
//! not act: it turns the oscillator's -3.4e-2 error into -1.2e-1).
use std::ptr::null_mut;

use physx_sys::*;
use stepbench_abi::*;

use crate::sdk::{take_error, Sdk};

/// The shape options of a scene with contacts.
#[derive(Clone, Copy)]
pub struct Settings {
    pub native_springs: bool,
    pub solver: PxSolverType,
    pub substeps: u32,
    /// PhysX's contact offset (default 0.02 m): contacts are made once
    /// shapes are this close. 1 mm by default here: at 0.02 m PGS's
    /// speculative contacts slow a falling ball the step before impact
    /// (bouncing ball apex 0.434 m of 0.64).
    pub contact_offset: f32,
}

pub struct World {
    scene: *mut PxScene,
    material: *mut PxMaterial,
    actors: Vec<*mut PxRigidActor>,
    /// Per particle: its dynamic actor, None when pinned.
    bodies: Vec<Option<*mut PxRigidDynamic>>,
    statics: Vec<*mut PxRigidActor>,
    joints: Vec<*mut PxJoint>,
    scene_ptr: *const sb_scene,
    native_springs: bool,
    dim: usize,
    x: Vec<f64>,
    v: Vec<f64>,
    f: Vec<f64>,
}

/// Filter categories (word0) and masks (word1); the rigid-body methods'
/// bodies use PARTICLE's (contacts.rs).
pub(crate) const PARTICLE: u32 = 1;
pub(crate) const STATIC: u32 = 2;

/// Contacts between shapes whose word0 (category) meets the other's word1
/// (mask): particles with statics always, with each other only under
/// `contact.pairs`. PhysX's default shader sets the pair flags first.
pub(crate) unsafe extern "C" fn filter(info: *mut FilterShaderCallbackInfo) -> PxFilterFlags {
    let info = &*info;
    let meets = info.filterData0.word0 & info.filterData1.word1 != 0 && info.filterData1.word0 & info.filterData0.word1 != 0;
    if meets { PxFilterFlags::empty() } else { PxFilterFlags::Suppress }
}

fn vec3(a: &[f64], dim: usize) -> PxVec3 {
    PxVec3 { x: a[0] as f32, y: a[1] as f32, z: if dim == 3 { a[2] as f32 } else { 0.0 } }
}

impl World {
    /// The scene as a PhysX scene, made under the SDK's lock. A world left
    /// half made is dropped (and released) after the lock is let go.
    ///
    /// # Safety
    /// `scene` stays alive and unchanged until the world is dropped.
    pub unsafe fn new(scene: *const sb_scene, settings: Settings) -> Result<World, String> {
        let (world, made) = {
            let guard = crate::sdk::sdk()?;
            let sdk = guard.as_ref().expect("created by sdk()");
            let mut world = World::empty(sdk, scene, settings)?;
            let made = world.populate(sdk.physics, settings);
            (world, made)
        };
        made.map(|()| world)
    }

    /// A PhysX scene and the scene's material, nothing in it yet.
    unsafe fn empty(sdk: &Sdk, scene: *const sb_scene, settings: Settings) -> Result<World, String> {
        let s = &*scene;
        let dim = s.dim as usize;
        let physics = sdk.physics;
        let mut desc = PxSceneDesc_new(PxPhysics_getTolerancesScale(physics));
        desc.gravity = vec3(&s.gravity, dim);
        desc.cpuDispatcher = sdk.dispatcher as *mut PxCpuDispatcher;
        desc.filterShader = get_default_simulation_filter_shader();
        enable_custom_filter_shader(&mut desc, filter, 1);
        desc.solverType = settings.solver;
        // Bounces at every speed. PhysX's default threshold is 0.2 x the
        // tolerance scale's speed (10 m/s here): 2 m/s; its range excludes 0
        // (PxSceneDesc::isValid refuses it), and 1e-6 m/s is below any
        // scene's speeds.
        desc.bounceThresholdVelocity = 1e-6;
        let px_scene = PxPhysics_createScene_mut(physics, &desc);
        if px_scene.is_null() {
            return Err(format!("physx: createScene failed: {}", take_error().unwrap_or_default()));
        }
        let mu = s.contact.friction as f32;
        let material = PxPhysics_createMaterial_mut(physics, mu, mu, s.contact.restitution as f32);
        // One material on every shape: whatever the combine rule, the pair's
        // coefficients are the scene's (PhysX averages by default).
        PxMaterial_setRestitutionCombineMode_mut(material, PxCombineMode::Average);
        PxMaterial_setFrictionCombineMode_mut(material, PxCombineMode::Average);
        Ok(World {
            scene: px_scene,
            material,
            actors: Vec::new(),
            bodies: Vec::new(),
            statics: Vec::new(),
            joints: Vec::new(),
            scene_ptr: scene,
            native_springs: settings.native_springs,
            dim,
            x: vec![0.0; dim * s.particle_count],
            v: vec![0.0; dim * s.particle_count],
            f: vec![0.0; dim * s.particle_count],
        })
    }

    /// The particles, colliders and (`distance_joint`) joints.
    unsafe fn populate(&mut self, physics: *mut PxPhysics, settings: Settings) -> Result<(), String> {
        let world = self;
        let s = &*world.scene_ptr;
        let dim = world.dim;
        let px_scene = world.scene;
        let contacts = s.collider_count > 0 || s.contact.pairs != 0;
        let mask = if s.contact.pairs != 0 { PARTICLE | STATIC } else { STATIC };
        let mut lock = PxRigidDynamicLockFlags::LockAngularX | PxRigidDynamicLockFlags::LockAngularY | PxRigidDynamicLockFlags::LockAngularZ;
        if dim == 2 {
            lock |= PxRigidDynamicLockFlags::LockLinearZ;
        }
        for p in particles(s) {
            let pose = PxTransform_new_1(&vec3(&p.x, dim));
            let actor: *mut PxRigidActor = if p.fixed != 0 {
                world.bodies.push(None);
                PxPhysics_createRigidStatic_mut(physics, &pose) as *mut PxRigidActor
            } else {
                let body = PxPhysics_createRigidDynamic_mut(physics, &pose);
                let rigid = body as *mut PxRigidBody;
                PxRigidBody_setMass_mut(rigid, p.mass as f32);
                PxRigidBody_setMassSpaceInertiaTensor_mut(rigid, &PxVec3 { x: 1.0, y: 1.0, z: 1.0 });
                PxRigidBody_setLinearDamping_mut(rigid, 0.0);
                PxRigidBody_setAngularDamping_mut(rigid, 0.0);
                PxRigidBody_setMaxLinearVelocity_mut(rigid, f32::MAX);
                PxRigidBody_setMaxDepenetrationVelocity_mut(rigid, f32::MAX);
                PxRigidDynamic_setSleepThreshold_mut(body, 0.0);
                PxRigidDynamic_setStabilizationThreshold_mut(body, 0.0);
                PxRigidDynamic_setRigidDynamicLockFlags_mut(body, lock);
                PxRigidDynamic_setSolverIterationCounts_mut(body, settings.substeps, 1);
                PxRigidDynamic_setLinearVelocity_mut(body, &vec3(&p.v, dim), true);
                world.bodies.push(Some(body));
                body as *mut PxRigidActor
            };
            if contacts {
                let sphere = PxSphereGeometry_new(p.radius as f32);
                world.attach(physics, actor, &sphere as *const _ as *const PxGeometry, settings, PARTICLE, mask);
            }
            PxScene_addActor_mut(px_scene, actor as *mut PxActor, std::ptr::null());
            world.actors.push(actor);
        }
        for c in colliders(s) {
            world.add_collider(physics, c, settings);
        }
        if settings.native_springs {
            for sp in springs(s) {
                let (a, b) = (world.actors[sp.a as usize], world.actors[sp.b as usize]);
                let identity = PxTransform_new_2(PxIDENTITY::PxIdentity);
                let joint = phys_PxDistanceJointCreate(physics, a, &identity, b, &identity);
                if joint.is_null() {
                    let why = take_error().unwrap_or_default();
                    return Err(format!("physx: spring {}-{}: PxDistanceJointCreate failed: {why}", sp.a, sp.b));
                }
                PxDistanceJoint_setMinDistance_mut(joint, sp.rest as f32);
                PxDistanceJoint_setMaxDistance_mut(joint, sp.rest as f32);
                PxDistanceJoint_setTolerance_mut(joint, 0.0);
                PxDistanceJoint_setStiffness_mut(joint, sp.k as f32);
                PxDistanceJoint_setDamping_mut(joint, sp.damping as f32);
                PxDistanceJoint_setDistanceJointFlags_mut(
                    joint,
                    PxDistanceJointFlags::MinDistanceEnabled | PxDistanceJointFlags::MaxDistanceEnabled | PxDistanceJointFlags::SpringEnabled,
                );
                // The scene's particles collide whether or not a spring joins them.
                PxJoint_setConstraintFlag_mut(joint as *mut PxJoint, PxConstraintFlag::CollisionEnabled, true);
                world.joints.push(joint as *mut PxJoint);
            }
        }
        match take_error() {
            Some(why) => Err(format!("physx: {why}")),
            None => Ok(()),
        }
    }

    /// An exclusive shape of `geometry` with the scene's material, contact
    /// offset `settings.contact_offset`, rest offset 0, filter words
    /// (category, mask).
    unsafe fn attach(&mut self, physics: *mut PxPhysics, actor: *mut PxRigidActor, geometry: *const PxGeometry, settings: Settings, category: u32, mask: u32) {
        let flags = PxShapeFlags::SimulationShape;
        let shape = PxPhysics_createShape_mut(physics, geometry, self.material, true, flags);
        PxShape_setContactOffset_mut(shape, settings.contact_offset);
        PxShape_setRestOffset_mut(shape, 0.0);
        PxShape_setSimulationFilterData_mut(shape, &PxFilterData_new_2(category, mask, 0, 0));
        PxRigidActor_attachShape_mut(actor, shape);
        PxShape_release_mut(shape); // the actor holds the one reference left
    }

    /// A static collider: a plane (PhysX's plane is x = 0 in its actor's
    /// frame, posed from the plane equation n.x - offset = 0), a sphere, or
    /// a box (2-D boxes get a half-depth of 1 km in z).
    unsafe fn add_collider(&mut self, physics: *mut PxPhysics, c: &sb_collider, settings: Settings) {
        let dim = self.dim;
        let actor = match c.type_ {
            SB_COLLIDER_PLANE => {
                let n = vec3(&c.normal, dim);
                let pose = phys_PxTransformFromPlaneEquation(&PxPlane_new_1(n.x, n.y, n.z, -c.offset as f32));
                let actor = PxPhysics_createRigidStatic_mut(physics, &pose) as *mut PxRigidActor;
                let plane = PxPlaneGeometry_new();
                self.attach(physics, actor, &plane as *const _ as *const PxGeometry, settings, STATIC, PARTICLE);
                actor
            }
            SB_COLLIDER_SPHERE => {
                let pose = PxTransform_new_1(&vec3(&c.center, dim));
                let actor = PxPhysics_createRigidStatic_mut(physics, &pose) as *mut PxRigidActor;
                let sphere = PxSphereGeometry_new(c.radius as f32);
                self.attach(physics, actor, &sphere as *const _ as *const PxGeometry, settings, STATIC, PARTICLE);
                actor
            }
            _ => {
                let mut half = [1000.0f64; 3];
                let mut centre = [0.0f64; 3];
                for d in 0..dim {
                    half[d] = 0.5 * (c.max[d] - c.min[d]);
                    centre[d] = 0.5 * (c.max[d] + c.min[d]);
                }
                let pose = PxTransform_new_1(&vec3(&centre, 3));
                let actor = PxPhysics_createRigidStatic_mut(physics, &pose) as *mut PxRigidActor;
                let cuboid = PxBoxGeometry_new(half[0] as f32, half[1] as f32, half[2] as f32);
                self.attach(physics, actor, &cuboid as *const _ as *const PxGeometry, settings, STATIC, PARTICLE);
                actor
            }
        };
        PxScene_addActor_mut(self.scene, actor as *mut PxActor, std::ptr::null());
        self.statics.push(actor);
    }

}

impl Instance for World {
    fn dof(&self) -> usize {
        self.dim * self.bodies.len()
    }

    /// Positions and velocities, dim numbers per particle.
    unsafe fn read(&self, x: &mut [f64], v: &mut [f64]) {
        let dim = self.dim;
        for (i, actor) in self.actors.iter().enumerate() {
            let p = PxRigidActor_getGlobalPose(*actor).p;
            let w = match self.bodies[i] {
                Some(body) => PxRigidDynamic_getLinearVelocity(body),
                None => PxVec3 { x: 0.0, y: 0.0, z: 0.0 },
            };
            let (p, w) = ([p.x, p.y, p.z], [w.x, w.y, w.z]);
            for d in 0..dim {
                x[i * dim + d] = p[d] as f64;
                v[i * dim + d] = w[d] as f64;
            }
        }
    }

    /// One simulate(h) with this step's forces, computed from the state at
    /// its start.
    ///
    /// # Safety
    /// The scene given to `new` is still alive.
    unsafe fn step(&mut self, h: f64) -> Result<(), String> {
        let s = &*self.scene_ptr;
        let dim = self.dim;
        if needs_adapter_forces(s, self.native_springs) {
            let (mut x, mut v) = (std::mem::take(&mut self.x), std::mem::take(&mut self.v));
            self.read(&mut x, &mut v);
            adapter_forces(s, self.native_springs, &x, &v, &mut self.f);
            (self.x, self.v) = (x, v);
            for (i, body) in self.bodies.iter().enumerate() {
                if let Some(body) = body {
                    let force = vec3(&self.f[i * dim..], dim); // cleared by the step
                    PxRigidBody_addForce_mut(*body as *mut PxRigidBody, &force, PxForceMode::Force, true);
                }
            }
        }
        PxScene_simulate_mut(self.scene, h as f32, null_mut(), null_mut(), 0, true);
        let mut error = 0u32;
        PxScene_fetchResults_mut(self.scene, true, &mut error);
        if let Some(why) = take_error() {
            return Err(format!("physx: {why} (a step of {h} s)"));
        }
        for body in self.bodies.iter().flatten() {
            let p = PxRigidActor_getGlobalPose(*body as *const PxRigidActor).p;
            let w = PxRigidDynamic_getLinearVelocity(*body);
            if ![p.x, p.y, p.z, w.x, w.y, w.z].iter().all(|c| c.is_finite()) {
                return Err(format!("physx: the state left float's range after a step of {h} s"));
            }
        }
        Ok(())
    }

}

impl Drop for World {
    /// Releases everything the world made, under the SDK's lock.
    fn drop(&mut self) {
        let _lock = crate::sdk::lock();
        unsafe { self.release() };
    }
}

impl World {
    unsafe fn release(&mut self) {
        for joint in self.joints.drain(..) {
            PxJoint_release_mut(joint);
        }
        for actor in self.actors.drain(..).chain(self.statics.drain(..)) {
            PxRigidActor_release_mut(actor);
        }
        PxScene_release_mut(self.scene);
        PxRefCounted_release_mut(self.material as *mut PxRefCounted);
    }
}
