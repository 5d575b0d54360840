//! Jolt Physics as a stepbench plugin: Jolt 5.0.0, built with JoltC by the
//! joltc-sys crate (0.3.1, pinned, feature double-precision) from its C++
//! source, behind the C ABI through adapters/rust_abi. JoltC 0.3.1 cannot
//! set a body's mass, gravity or the physics settings, and has no
//! constraints; those calls are the C++ shim's (shim/jolt_world.cpp, its
//! interface shim/jolt_world.h, declared again below), compiled with
//! Jolt's own definitions.
//!
//! Springs: `forces` applies them (the core's formula) with drag as forces
//! each step; `distance_constraint` makes each a DistanceConstraint with
//! minimum = maximum = rest length whose limits' spring is in
//! stiffness-and-damping mode (k and c as the scene gives them). Option
//! `substeps=N`: Jolt's collision steps per Update (default 1).
//!
//! Rigid bodies and joints: methods `gyro_off` (Jolt's default, no
//! gyroscopic term) and `gyro_on` (mApplyGyroscopicForce), src/bodies.rs
//! and shim/jolt_bodies.cpp (its own PhysicsSystem: bodies with mass and
//! inertia provided, HingeConstraint, PointConstraint); a 3-D particle
//! scene given to them runs as `forces` (a particle has no rotation to
//! turn); bodies beside particles or springs are refused. In a scene with
//! planes or `contact.pairs` the bodies collide (issue 24: their shapes on
//! the planes and each other, every contact setting in
//! shim/jolt_bodies.cpp).
use std::ffi::{c_char, c_int, c_uint, c_void};

mod bodies;
use bodies::{gyro_method, Rigid, RigidOptions, JOINTED_CAPS, RIGID_CAPS};

use stepbench_abi::*;

// The crate that builds and links Jolt (libJolt.a, libjoltc.a); nothing of
// its Rust bindings is called, so it is named to be linked.
extern crate joltc_sys;

#[repr(C)]
struct sbj_world {
    _private: [u8; 0],
}

#[repr(C)]
struct sbj_world_settings {
    gravity: [f64; 3],
    restitution: f32,
    friction: f32,
    particle_pairs: c_int,
    dim: c_int,
    max_bodies: c_uint,
    collision_steps: c_uint,
}

extern "C" {
    fn sbj_verify_build() -> c_int;
    fn sbj_world_new(settings: *const sbj_world_settings) -> *mut sbj_world;
    fn sbj_world_free(w: *mut sbj_world);
    fn sbj_add_particle(w: *mut sbj_world, x: *const f64, v: *const f64, mass: f64, radius: f64, collides: c_int, fixed: c_int) -> c_int;
    fn sbj_add_plane(w: *mut sbj_world, normal: *const f64, offset: f64) -> c_int;
    fn sbj_add_sphere(w: *mut sbj_world, center: *const f64, radius: f64) -> c_int;
    fn sbj_add_box(w: *mut sbj_world, min: *const f64, max: *const f64) -> c_int;
    fn sbj_add_spring(w: *mut sbj_world, a: c_int, b: c_int, rest: f64, k: f64, c: f64) -> c_int;
    fn sbj_add_force(w: *mut sbj_world, particle: c_int, f: *const f64);
    fn sbj_step(w: *mut sbj_world, h: f64, error: *mut c_int) -> c_int;
    fn sbj_read(w: *const sbj_world, particle: c_int, x: *mut f64, v: *mut f64);
    fn sbj_pairs(
        centers: *const f64,
        radii: *const f64,
        n: usize,
        dim: c_int,
        optimize: c_int,
        visit: unsafe extern "C" fn(context: *mut c_void, i: u32, j: u32) -> c_int,
        context: *mut c_void,
        build_ns: *mut u64,
        query_ns: *mut u64,
    ) -> c_int;
}

const CAPS: u64 = SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAPS_RIGID_BODY_ENGINE;

const PAIR_CAPS: u64 = SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_PAIR_QUERY;

static PAIR_METHODS: StaticMethods<2> = StaticMethods([
    sb_method {
        name: c"broad_phase".as_ptr(),
        description: c"Jolt's broad phase (quad trees): static sphere bodies added in one batch, one CollideAABox query per sphere".as_ptr(),
        order: 0,
        capabilities: PAIR_CAPS,
    },
    sb_method {
        name: c"broad_phase_optimized".as_ptr(),
        description: c"the same after PhysicsSystem::OptimizeBroadPhase()".as_ptr(),
        order: 0,
        capabilities: PAIR_CAPS,
    },
]);

/// What the shim's pair visitor needs: the spheres and the host's buffer.
struct Visitor<'a> {
    query: PairQuery<'a>,
    sink: &'a mut PairSink,
}

unsafe extern "C" fn visit_pair(context: *mut c_void, i: u32, j: u32) -> c_int {
    let v = &mut *(context as *mut Visitor);
    v.sink.offer(v.query.centers, v.query.radii, v.query.dim, i as usize, j as usize) as c_int
}

unsafe extern "C" fn pairs(
    method: *const c_char,
    n: usize,
    dim: c_int,
    centers: *const f64,
    radii: *const f64,
    out: *mut sb_pair_output,
    err: *mut c_char,
    err_size: usize,
) -> sb_status {
    answer_pairs("jolt", &PAIR_METHODS.0, method, n, dim, centers, radii, out, err, err_size, |query, sink| {
        require_cpu()?;
        let (c, r) = (query.centers, query.radii);
        let optimize = (query.method == "broad_phase_optimized") as c_int;
        let mut visitor = Visitor { query, sink };
        let context = &mut visitor as *mut Visitor as *mut c_void;
        let (mut build_ns, mut query_ns) = (0u64, 0u64);
        if sbj_pairs(c.as_ptr(), r.as_ptr(), n, dim, optimize, visit_pair, context, &mut build_ns, &mut query_ns) != 0 {
            return Err((SB_ERR_NOMEM, format!("jolt: the broad phase could not take {n} bodies")));
        }
        Ok((build_ns, query_ns))
    })
}

static METHODS: StaticMethods<4> = StaticMethods([
    sb_method {
        name: c"forces".as_ptr(),
        description: c"springs and drag as forces the adapter applies each step; Jolt integrates (symplectic Euler, positions double, velocities float; substeps=N collision steps)".as_ptr(),
        order: 1,
        capabilities: CAPS,
    },
    sb_method {
        name: c"distance_constraint".as_ptr(),
        description: c"springs as DistanceConstraints (min = max = rest) with stiffness-and-damping springs k, c; drag as a force".as_ptr(),
        order: 1,
        capabilities: CAPS,
    },
    sb_method {
        name: c"gyro_off".as_ptr(),
        description: c"rigid bodies: semi-implicit Euler, exp-map rotation (float), gyroscopic term off (Jolt's default); hinge/point constraints, velocity_steps=10 position_steps=2 baumgarte=0.2 substeps=1 (Jolt's defaults); damping 0, no speed caps, no sleeping; contacts (planes as a 2 km x 2 m static box, body pairs): friction a cone per point, combine sqrt(mu1 mu2), restitution max(e1, e2) at every speed (mMinVelocityForRestitution 0; 1 m/s), mPenetrationSlop 1e-3 m (0.02), mSpeculativeContactDistance 1e-3 m (0.02), box convex radius 0 (0.05), no CCD, one thread (threads=N: a pool of N - 1 workers beside it)".as_ptr(),
        order: 1,
        capabilities: RIGID_CAPS,
    },
    sb_method {
        name: c"gyro_on".as_ptr(),
        description: c"rigid bodies: as gyro_off with mApplyGyroscopicForce: an explicit gyroscopic step in the principal frame rescaled to keep |L|; contacts as gyro_off".as_ptr(),
        order: 1,
        capabilities: RIGID_CAPS,
    },
]);

/// Jolt's default build uses these instructions throughout (JPH_USE_AVX2,
/// -mavx2 -mbmi -mpopcnt -mlzcnt -mf16c -mfma): the first that this CPU
/// lacks, if any.
fn missing_cpu_feature() -> Option<&'static str> {
    macro_rules! first_missing {
        ($($f:tt),*) => {{ $( if !std::arch::is_x86_feature_detected!($f) { return Some($f); } )* None }};
    }
    first_missing!("sse4.1", "sse4.2", "avx", "avx2", "bmi1", "popcnt", "lzcnt", "f16c", "fma")
}

/// SB_ERR_UNSUPPORTED naming the instruction set this CPU lacks: no Jolt
/// code may run on it.
fn require_cpu() -> Result<(), (sb_status, String)> {
    match missing_cpu_feature() {
        Some(feature) => Err((SB_ERR_UNSUPPORTED, format!("jolt: this CPU lacks {feature}, which Jolt's default build (AVX2) uses"))),
        None => Ok(()),
    }
}

/// Largest position, or velocity times h, before the run is ended (Jolt's
/// velocities are float, 3.4e38 at most).
const FLOAT_STATE_LIMIT: f64 = 1e30;

/// A particle scene in Jolt (methods forces and distance_constraint).
struct Particles {
    world: *mut sbj_world,
    scene: *const sb_scene,
    native_springs: bool,
    dim: usize,
    x: Vec<f64>,
    v: Vec<f64>,
    f: Vec<f64>,
}

fn point3(a: &[f64], dim: usize) -> [f64; 3] {
    [a[0], a[1], if dim == 3 { a[2] } else { 0.0 }]
}

impl Particles {
    unsafe fn new(scene: *const sb_scene, native_springs: bool, substeps: usize) -> Result<Particles, String> {
        let s = &*scene;
        let dim = s.dim as usize;
        let contacts = s.collider_count > 0 || s.contact.pairs != 0;
        let settings = sbj_world_settings {
            gravity: point3(&s.gravity, dim),
            restitution: s.contact.restitution as f32,
            friction: s.contact.friction as f32,
            particle_pairs: (s.contact.pairs != 0) as c_int,
            dim: s.dim,
            max_bodies: (s.particle_count + s.collider_count + 16) as c_uint,
            collision_steps: substeps as c_uint,
        };
        let world = Particles {
            world: sbj_world_new(&settings),
            scene,
            native_springs,
            dim,
            x: vec![0.0; dim * s.particle_count],
            v: vec![0.0; dim * s.particle_count],
            f: vec![0.0; dim * s.particle_count],
        };
        for (i, p) in particles(s).iter().enumerate() {
            let (x, v) = (point3(&p.x, dim), point3(&p.v, dim));
            if sbj_add_particle(world.world, x.as_ptr(), v.as_ptr(), p.mass, p.radius, contacts as c_int, p.fixed) < 0 {
                return Err(format!("jolt: particle {i}: Jolt made no body (its body limit)"));
            }
        }
        for (i, c) in colliders(s).iter().enumerate() {
            let made = match c.type_ {
                SB_COLLIDER_PLANE => sbj_add_plane(world.world, point3(&c.normal, dim).as_ptr(), c.offset),
                SB_COLLIDER_SPHERE => sbj_add_sphere(world.world, point3(&c.center, dim).as_ptr(), c.radius),
                _ => {
                    // a 2-D box is a 3-D box 2 km deep in z
                    let (mut lo, mut hi) = ([-1000.0; 3], [1000.0; 3]);
                    lo[..dim].copy_from_slice(&c.min[..dim]);
                    hi[..dim].copy_from_slice(&c.max[..dim]);
                    sbj_add_box(world.world, lo.as_ptr(), hi.as_ptr())
                }
            };
            if made < 0 {
                return Err(format!("jolt: colliders[{i}]: Jolt made no body"));
            }
        }
        if native_springs {
            for sp in springs(s) {
                if sbj_add_spring(world.world, sp.a as c_int, sp.b as c_int, sp.rest, sp.k, sp.damping) < 0 {
                    return Err(format!("jolt: spring {}-{}: Jolt made no DistanceConstraint", sp.a, sp.b));
                }
            }
        }
        Ok(world)
    }
}

impl Particles {
    fn dof(&self) -> usize {
        self.x.len()
    }

    unsafe fn read(&self, x: &mut [f64], v: &mut [f64]) {
        let dim = self.dim;
        for i in 0..x.len() / dim {
            let (mut p, mut w) = ([0.0; 3], [0.0; 3]);
            sbj_read(self.world, i as c_int, p.as_mut_ptr(), w.as_mut_ptr());
            x[i * dim..(i + 1) * dim].copy_from_slice(&p[..dim]);
            v[i * dim..(i + 1) * dim].copy_from_slice(&w[..dim]);
        }
    }

    unsafe fn step(&mut self, h: f64) -> Result<(), String> {
        let s = &*self.scene;
        let dim = self.dim;
        if needs_adapter_forces(s, self.native_springs) {
            let (mut x, mut v) = (std::mem::take(&mut self.x), std::mem::take(&mut self.v));
            self.read(&mut x, &mut v);
            adapter_forces(s, self.native_springs, &x, &v, &mut self.f);
            (self.x, self.v) = (x, v);
            for (i, p) in particles(s).iter().enumerate() {
                if p.fixed == 0 {
                    let force = point3(&self.f[i * dim..], dim);
                    // `!(a <= b)`, not `a > b`: a NaN force ends the run too.
                    if let Some(f) = force.iter().find(|f| !((*f * h / p.mass).abs() <= FLOAT_STATE_LIMIT)) {
                        return Err(format!("jolt: particle {i}'s velocity would leave float's range ({f:e} N on it)"));
                    }
                    sbj_add_force(self.world, i as c_int, force.as_ptr()); // cleared by the step
                }
            }
        }
        let mut error: c_int = 0;
        if sbj_step(self.world, h, &mut error) != 0 {
            return Err(format!("jolt: PhysicsSystem::Update failed (EPhysicsUpdateError {error}) in a step of {h} s"));
        }
        let (mut x, mut v) = (std::mem::take(&mut self.x), std::mem::take(&mut self.v));
        self.read(&mut x, &mut v);
        let in_range = x.iter().zip(&v).all(|(p, w)| p.abs() <= FLOAT_STATE_LIMIT && (w * h).abs() <= FLOAT_STATE_LIMIT);
        (self.x, self.v) = (x, v);
        if !in_range {
            return Err(format!("jolt: the state left float's range after a step of {h} s"));
        }
        Ok(())
    }
}

impl Drop for Particles {
    fn drop(&mut self) {
        unsafe { sbj_world_free(self.world) };
    }
}

/// An instance: a particle scene or a scene of rigid bodies and joints.
enum World {
    Particles(Particles),
    Rigid(Rigid),
}

impl Instance for World {
    fn dof(&self) -> usize {
        match self {
            World::Particles(p) => p.dof(),
            World::Rigid(_) => 0,
        }
    }

    unsafe fn read(&self, x: &mut [f64], v: &mut [f64]) {
        if let World::Particles(p) = self {
            p.read(x, v);
        }
    }

    unsafe fn step(&mut self, h: f64) -> Result<(), String> {
        match self {
            World::Particles(p) => p.step(h),
            World::Rigid(r) => r.step(h),
        }
    }

    unsafe fn read_bodies(&self, out: &mut [sb_body_state]) -> Result<(), String> {
        match self {
            World::Rigid(r) => {
                r.read_bodies(out);
                Ok(())
            }
            World::Particles(_) => Ok(()), // no bodies: body_count is 0
        }
    }

    fn body_count(&self) -> usize {
        match self {
            World::Rigid(r) => r.body_count(),
            World::Particles(_) => 0,
        }
    }
}

unsafe extern "C" fn create(
    scene: *const sb_scene,
    method: *const c_char,
    options: *const sb_option,
    option_count: usize,
    out: *mut *mut sb_instance,
    err: *mut c_char,
    err_size: usize,
) -> sb_status {
    create_instance(out, err, err_size, || {
        let gyroscopic = gyro_method(method);
        let (native, rigid) = match gyroscopic {
            Some(g) => (false, Some(RigidOptions::parse(g, options, option_count)?)),
            None => {
                let native = native_springs_method("jolt", method, "distance_constraint").map_err(|(status, _)| {
                    (status, format!("jolt: no method \"{}\" (forces, distance_constraint, gyro_off, gyro_on)", text(method)))
                })?;
                (native, None)
            }
        };
        let substeps = match rigid {
            Some(o) => o.substeps,
            None => substeps_option("jolt", options, option_count)?,
        };
        require_cpu()?;
        if sbj_verify_build() != 0 {
            return Err((SB_ERR_INTERNAL, "jolt: the shim and the Jolt library disagree on Jolt's version or feature flags".into()));
        }
        let s = &*scene;
        if let Some(o) = rigid {
            if !bodies(s).is_empty() {
                return Ok(World::Rigid(Rigid::new(s, &o)?));
            }
            // a particle scene: the particles as in `forces` (no rotation
            // to turn), without contacts (those are `forces`' own)
            refuse_inexpressible("jolt", s, JOINTED_CAPS, "sphere shape")?;
        } else {
            refuse_inexpressible("jolt", s, CAPS, "sphere shape")?;
        }
        Particles::new(scene, native, substeps).map(World::Particles).map_err(|e| (SB_ERR_UNSUPPORTED, e))
    })
}

// The one exported symbol. No Jolt code runs before the first instance or
// pair query, which check the CPU first.
plugin_entry!(EngineParts {
    name: c"jolt".as_ptr(),
    version: c"5.0.0".as_ptr(), // JPH_VERSION_MAJOR.MINOR.PATCH of joltc-sys 0.3.1+Jolt-5.0.0, checked by sbj_verify_build
    precision: SB_PRECISION_FLOAT,
    capabilities: CAPS | RIGID_CAPS,
    methods: &METHODS.0,
    create,
    step: step_instance::<World>,
    read_state: read_state_instance::<World>,
    destroy: destroy_instance::<World>,
    pair_methods: &PAIR_METHODS.0,
    pairs: Some(pairs),
    read_bodies: Some(read_bodies_instance::<World>),
});
