//! Rapier as a stepbench plugin: rapier2d-f64 and rapier3d-f64 (0.36.1,
//! pinned in Cargo.toml) behind the C ABI of core/include/stepbench/plugin.h,
//! through its Rust mirror (adapters/rust_abi). The one exported symbol is
//! `sb_plugin_entry`; every other `extern "C"` function is reached through
//! the descriptor and catches panics at its edge.
use std::ffi::c_char;

use stepbench_abi::*;

mod bodies;

mod d2 {
    use rapier2d_f64 as rapier;
    const DIM: usize = 2;
    fn to_vector(a: &[f64]) -> rapier::math::Vector {
        rapier::math::Vector::new(a[0], a[1])
    }
    fn cuboid(half: &[f64]) -> rapier::prelude::ColliderBuilder {
        rapier::prelude::ColliderBuilder::cuboid(half[0], half[1])
    }
    include!("world.rs");
    pub mod pairs {
        use super::{rapier, to_vector, DIM};
        include!("pairs.rs");
    }
}

mod d3 {
    use rapier3d_f64 as rapier;
    const DIM: usize = 3;
    fn to_vector(a: &[f64]) -> rapier::math::Vector {
        rapier::math::Vector::new(a[0], a[1], a[2])
    }
    fn cuboid(half: &[f64]) -> rapier::prelude::ColliderBuilder {
        rapier::prelude::ColliderBuilder::cuboid(half[0], half[1], half[2])
    }
    include!("world.rs");
    pub mod pairs {
        use super::{rapier, to_vector, DIM};
        include!("pairs.rs");
    }
}

/// A Rapier world of the scene's dimension: particles (`forces`,
/// `spring_joint`) or rigid bodies and joints (bodies.rs).
enum World {
    D2(d2::World),
    D3(d3::World),
    Bodies2(bodies::d2::Bodies),
    Bodies3(bodies::d3::Bodies),
}

impl Instance for World {
    fn dof(&self) -> usize {
        match self {
            World::D2(w) => 2 * w.particle_count(),
            World::D3(w) => 3 * w.particle_count(),
            World::Bodies2(_) | World::Bodies3(_) => 0,
        }
    }
    unsafe fn read(&self, x: &mut [f64], v: &mut [f64]) {
        match self {
            World::D2(w) => w.read(x, v),
            World::D3(w) => w.read(x, v),
            World::Bodies2(_) | World::Bodies3(_) => {}
        }
    }
    unsafe fn step(&mut self, h: f64) -> Result<(), String> {
        match self {
            World::D2(w) => w.step(h),
            World::D3(w) => w.step(h),
            World::Bodies2(w) => w.step(h),
            World::Bodies3(w) => w.step(h),
        }
    }
    unsafe fn read_bodies(&self, out: &mut [sb_body_state]) -> Result<(), String> {
        match self {
            World::Bodies2(w) => w.read(out),
            World::Bodies3(w) => w.read(out),
            World::D2(_) | World::D3(_) => {}
        }
        Ok(())
    }
    fn body_count(&self) -> usize {
        match self {
            World::Bodies2(w) => w.body_count(),
            World::Bodies3(w) => w.body_count(),
            World::D2(_) | World::D3(_) => 0,
        }
    }
}

/// The particle methods' capabilities.
const CAPS: u64 = SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAPS_RIGID_BODY_ENGINE;

/// The rigid-body methods' capabilities (without the dimensions).
const RIGID_CAPS: u64 = SB_CAP_RIGID_BODIES | SB_CAP_HINGE_JOINTS | SB_CAP_BALL_JOINTS;

/// What the rigid-body methods collide (issue 24): bodies against planes and
/// each other, with friction and restitution (bodies.rs).
const BODY_CONTACT_CAPS: u64 = SB_CAP_PLANE | SB_CAP_SPHERE_CONTACTS | SB_CAP_FRICTION | SB_CAP_RESTITUTION;

const PAIR_CAPS: u64 = SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_PAIR_QUERY;

static PAIR_METHODS: StaticMethods<3> = StaticMethods([
    sb_method {
        name: c"bvh_binned".as_ptr(),
        description: c"parry's BVH (Rapier's broad-phase tree) built with binned SAH, traversed against itself".as_ptr(),
        order: 0,
        capabilities: PAIR_CAPS,
    },
    sb_method {
        name: c"bvh_ploc".as_ptr(),
        description: c"the same tree built by locally-ordered clustering (PLOC)".as_ptr(),
        order: 0,
        capabilities: PAIR_CAPS,
    },
    sb_method {
        name: c"bvh_insert".as_ptr(),
        description: c"the same tree built by inserting the spheres one by one, as the broad phase adds colliders".as_ptr(),
        order: 0,
        capabilities: PAIR_CAPS,
    },
]);

unsafe extern "C" fn pairs(
    method: *const c_char,
    n: usize,
    dim: std::ffi::c_int,
    centers: *const f64,
    radii: *const f64,
    out: *mut sb_pair_output,
    err: *mut c_char,
    err_size: usize,
) -> sb_status {
    answer_pairs("rapier", &PAIR_METHODS.0, method, n, dim, centers, radii, out, err, err_size, |q, sink| {
        let (c, r) = (q.centers, q.radii);
        Ok(match (q.dim, q.method) {
            (2, "bvh_insert") => d2::pairs::pairs(d2::pairs::Build::Insert, c, r, sink),
            (2, "bvh_ploc") => d2::pairs::pairs(d2::pairs::Build::Strategy(rapier2d_f64::parry::partitioning::BvhBuildStrategy::Ploc), c, r, sink),
            (2, _) => d2::pairs::pairs(d2::pairs::Build::Strategy(rapier2d_f64::parry::partitioning::BvhBuildStrategy::Binned), c, r, sink),
            (_, "bvh_insert") => d3::pairs::pairs(d3::pairs::Build::Insert, c, r, sink),
            (_, "bvh_ploc") => d3::pairs::pairs(d3::pairs::Build::Strategy(rapier3d_f64::parry::partitioning::BvhBuildStrategy::Ploc), c, r, sink),
            _ => d3::pairs::pairs(d3::pairs::Build::Strategy(rapier3d_f64::parry::partitioning::BvhBuildStrategy::Binned), c, r, sink),
        })
    })
}

static METHODS: StaticMethods<5> = StaticMethods([
    sb_method {
        name: c"forces".as_ptr(),
        description: c"springs and drag as forces the adapter applies each step; Rapier integrates (symplectic Euler, 1 substep; substeps=N)".as_ptr(),
        order: 1,
        capabilities: CAPS,
    },
    sb_method {
        name: c"spring_joint".as_ptr(),
        description: c"springs as Rapier SpringJoints (implicit, force-based), drag as a force (1 substep; substeps=N)".as_ptr(),
        order: 1,
        capabilities: CAPS,
    },
    sb_method {
        name: c"impulse_joints_gyro_explicit".as_ptr(),
        description: c"rigid bodies, joints as ImpulseJoints (maximal coordinates, soft: joint_frequency=1e6 Hz, joint_damping_ratio=1); TGS-soft symplectic Euler, linearised quaternion step, substeps=4 (pgs_iterations=1, stabilization_iterations=1); gyroscopic term explicit per substep with |L| rescaled (Rapier's default); no damping, no sleep, pi/4 a step cap lifted; contacts: shapes as ball, cuboid, capsule_y colliders (density 0), planes as HalfSpaces, friction_model=coulomb (a cone at each point; Rapier's default Simplified: one row a manifold and a twist), Average combine of equal mu and e, restitution without a velocity threshold (new contacts bounce, lasting ones only at e >= 1), soft contacts contact_frequency=30 Hz, static_contact_frequency=60 Hz, contact_damping_ratio=10, push-out capped at 3 m/s, no slop dead zone, prediction distance 0.02 m, contact skin 0, friction in the relax pass only, contact_recycling=1 (Rapier's default: points kept until 0.05 m of motion), CCD off; free particles as in forces".as_ptr(),
        order: 1,
        capabilities: SB_CAP_DIM2 | SB_CAP_DIM3 | RIGID_CAPS | BODY_CONTACT_CAPS,
    },
    sb_method {
        name: c"impulse_joints_gyro_off".as_ptr(),
        description: c"impulse_joints_gyro_explicit with the gyroscopic term off per body (w held between joint impulses; 3-D only); contacts as impulse_joints_gyro_explicit".as_ptr(),
        order: 1,
        capabilities: SB_CAP_DIM3 | RIGID_CAPS | BODY_CONTACT_CAPS,
    },
    sb_method {
        name: c"multibody".as_ptr(),
        description: c"rigid bodies, joints as a MultibodyJointSet (reduced coordinates, tree walked from the world, joint damping 0.1 set to 0); links' gyroscopic term always on (bias force, linearised in the augmented mass); free bodies as impulse_joints_gyro_explicit; substeps=4; contacts as impulse_joints_gyro_explicit (a link's contacts are Rapier's generic constraints, always a Coulomb cone); free particles as in forces".as_ptr(),
        order: 1,
        capabilities: SB_CAP_DIM2 | SB_CAP_DIM3 | RIGID_CAPS | BODY_CONTACT_CAPS,
    },
]);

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
        let s = &*scene;
        let rigid = match text(method) {
            "impulse_joints_gyro_explicit" => Some(bodies::Settings::new(false, true)),
            "impulse_joints_gyro_off" if s.dim == 2 => {
                return Err((SB_ERR_UNSUPPORTED, "rapier: impulse_joints_gyro_off is 3-D only (no gyroscopic term in 2-D: use impulse_joints_gyro_explicit)".into()));
            }
            "impulse_joints_gyro_off" => Some(bodies::Settings::new(false, false)),
            "multibody" => Some(bodies::Settings::new(true, true)),
            _ => None,
        };
        if let Some(set) = rigid {
            let set = set.parse(options, option_count, s.dim)?;
            if bodies(s).is_empty() {
                // Free particles only (the method claims nothing else of a
                // particle scene): as in `forces`, with the method's substeps.
                refuse_inexpressible("rapier", s, SB_CAP_DIM2 | SB_CAP_DIM3 | RIGID_CAPS | BODY_CONTACT_CAPS, "ball collider")?;
                return Ok(match s.dim {
                    2 => World::D2(d2::World::new(scene, false, set.substeps)),
                    _ => World::D3(d3::World::new(scene, false, set.substeps)),
                });
            }
            return Ok(match s.dim {
                2 => World::Bodies2(bodies::d2::Bodies::new(scene, text(method), set)?),
                _ => World::Bodies3(bodies::d3::Bodies::new(scene, text(method), set)?),
            });
        }
        let native = native_springs_method_of("rapier", method)?;
        let substeps = substeps_option("rapier", options, option_count)?;
        refuse_inexpressible("rapier", s, CAPS, "ball collider")?;
        Ok(match s.dim {
            2 => World::D2(d2::World::new(scene, native, substeps)),
            _ => World::D3(d3::World::new(scene, native, substeps)),
        })
    })
}

/// `forces` (false) or `spring_joint` (true); SB_ERR_INVALID naming every
/// method otherwise.
///
/// # Safety
/// `method` is a C string.
unsafe fn native_springs_method_of(engine: &str, method: *const c_char) -> Result<bool, (sb_status, String)> {
    native_springs_method(engine, method, "spring_joint").map_err(|(status, _)| {
        let names: Vec<&str> = METHODS.0.iter().map(|m| text(m.name)).collect();
        (status, format!("{engine}: no method \"{}\" ({})", text(method), names.join(", ")))
    })
}

// The one exported symbol.
plugin_entry!(EngineParts {
    name: c"rapier".as_ptr(),
    version: static_c_str!(rapier3d_f64::VERSION),
    precision: SB_PRECISION_DOUBLE,
    capabilities: CAPS | RIGID_CAPS | BODY_CONTACT_CAPS,
    methods: &METHODS.0,
    create,
    step: step_instance::<World>,
    read_state: read_state_instance::<World>,
    destroy: destroy_instance::<World>,
    pair_methods: &PAIR_METHODS.0,
    pairs: Some(pairs),
    read_bodies: Some(read_bodies_instance::<World>),
});
