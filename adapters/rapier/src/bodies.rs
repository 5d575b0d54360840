//! Rigid bodies and joints (ABI 1.3) as Rapier bodies, in 2-D and 3-D.
//!
//! Each scene body is a dynamic RigidBody at the body frame's pose (its
//! origin is the centre of mass: local com 0), its mass and principal
//! moments given as `additional_mass_properties` (its collider, if any, has
//! density 0, so nothing adds to them), never asleep, no damping, and
//! `allow_fast_rotation` on,
//! which lifts Rapier's cap of pi/4 rad of rotation a step (worker.rs,
//! MAX_ROTATION, applied to every body without that flag). The world is one
//! fixed body at the identity. A joint becomes a GenericJoint whose frame
//! is the same world frame at t = 0 seen from each body (anchor at the
//! scene's anchor; for a hinge, the frame's x axis on the scene's axis, the
//! axis Rapier's revolute joint turns about), so the joint starts with zero
//! error and angle.
//!
//! - `impulse_joints_*`: ImpulseJointSet (maximal coordinates; each joint
//!   a soft constraint, natural frequency 1e6 Hz and damping ratio 1 by
//!   default, solved by TGS-soft in each substep). `_gyro_explicit` keeps
//!   Rapier's default gyroscopic term: explicit, once per substep, with the
//!   body-frame momentum rescaled to its old length (rigid_body.rs,
//!   `gyroscopic_corrected_angvel`); `_gyro_off` turns it off per body.
//! - `multibody`: MultibodyJointSet (reduced coordinates). The tree is found
//!   from the world; a loop or a jointed group that does not reach the world
//!   is refused. The links' gyroscopic term is always on (in the bias force
//!   and, linearised, in the augmented mass: multibody.rs); the per-joint
//!   damping Rapier gives every angular dof (0.1) is set to 0. Bodies
//!   without a joint are free bodies as in `impulse_joints_gyro_explicit`.
//!
//! Contacts (issue 24), in every method: a body's shape is a collider at
//! its centre (ball, cuboid, capsule_y: the scene's capsule is along the
//! body's y axis), a plane collider a fixed body's HalfSpace (the exact
//! half-space, not a big box) at normal * offset. Bodies meet the planes
//! always and each other only with `contact.pairs` (collision groups);
//! jointed bodies never meet each other (`contacts_enabled(false)`). Every
//! collider has the scene's mu and e with the Average rule on both
//! (CoefficientCombineRule, Rapier's default, set): equal on both sides,
//! the pair gets the scene's. What the solver does with them (0.36.1's
//! sources): friction per contact point, the impulse in the tangent plane
//! capped to mu times the normal impulse (a cone: `simd_cap_magnitude`),
//! with `FrictionModel::Coulomb` set (the default, Simplified, is one
//! friction row per manifold plus a twist row, option
//! `friction_model=simplified`; 2-D has no choice: one tangent a point;
//! measured, a 3-D box slides 10.6 % fast on Coulomb cones and at the
//! closed form on Simplified: test_rigid_rapier.cpp says why); friction
//! solved in the unbiased (relax) pass only
//! (`friction_in_bias_pass` false, the default). Restitution has no
//! velocity threshold: a new contact point (no impulse the step before)
//! bounces when e > 0, a lasting one only when e >= 1, and the bounce is
//! applied once after the substeps (`apply_restitution`). Penetration is
//! recovered by soft contacts (TGS-soft, per substep): natural frequency
//! 30 Hz and damping ratio 10 between dynamic bodies, 60 Hz and 10 against
//! a fixed one, the push-out capped at 3 m/s (`max_corrective_velocity`),
//! with no dead zone (0.36.1's `allowed_linear_error`, 5 mm, is only the
//! CCD standoff); speculative contacts from 0.02 m apart
//! (`prediction_distance`, solved rigidly while apart); contact skin 0;
//! warm start 1; contact recycling on (Rapier's default: a pair's points
//! and lever arms stay frozen until it has moved 0.05 m; option
//! `contact_recycling=0` recomputes them every step, and then the 3-D
//! ten-box stack falls at 30 Hz); CCD off (`max_ccd_substeps` 0: no
//! automatic CCD either). Each of these is set explicitly in
//! `contact_parameters`; the softness and recycling are method options.
//!
//! The shared code is `rigid_world!`, expanded in `d2` and `d3` beside each
//! dimension's frames (pose, angular velocity, mass, joint axes, shapes).
use stepbench_abi::*;

/// What a rigid-body method sets, beside the scene.
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    /// Reduced coordinates (MultibodyJointSet) or maximal (ImpulseJointSet).
    pub multibody: bool,
    /// The per-body gyroscopic flag (3-D; Rapier's default true).
    pub gyroscopic: bool,
    /// `num_solver_iterations`: Rapier's substeps (default 4).
    pub substeps: usize,
    /// `num_internal_pgs_iterations` (default 1).
    pub pgs_iterations: usize,
    /// `num_internal_stabilization_iterations` (default 1).
    pub stabilization_iterations: usize,
    /// Impulse joints' softness: natural frequency, Hz (default 1e6).
    pub joint_frequency: f64,
    /// Impulse joints' softness: damping ratio (default 1).
    pub joint_damping_ratio: f64,
    /// Contacts between dynamic bodies: natural frequency, Hz (default 30).
    pub contact_frequency: f64,
    /// Contacts with a fixed body (the planes): natural frequency, Hz (default 60).
    pub static_contact_frequency: f64,
    /// Contacts' damping ratio, both kinds (default 10).
    pub contact_damping_ratio: f64,
    /// 3-D: `FrictionModel::Coulomb` (true: a friction cone at every contact
    /// point, set) or Rapier's default `Simplified` (false: one friction
    /// constraint per manifold and a twist constraint).
    pub coulomb_friction: bool,
    /// `contact_recycling` (default true): a pair that moved less than
    /// 0.05 m keeps its contact points and lever arms.
    pub contact_recycling: bool,
}

impl Settings {
    /// Rapier's own defaults for a method.
    pub fn new(multibody: bool, gyroscopic: bool) -> Settings {
        Settings {
            multibody,
            gyroscopic,
            substeps: 4,
            pgs_iterations: 1,
            stabilization_iterations: 1,
            joint_frequency: 1.0e6,
            joint_damping_ratio: 1.0,
            contact_frequency: 30.0,
            static_contact_frequency: 60.0,
            contact_damping_ratio: 10.0,
            coulomb_friction: true,
            contact_recycling: true,
        }
    }

    /// The options a rigid-body method takes, over its defaults; SB_ERR_INVALID
    /// naming a bad one. The joint softness applies to impulse joints only;
    /// `friction_model` (coulomb or simplified) to 3-D scenes only.
    ///
    /// # Safety
    /// `opts` points to `count` options (or count is 0).
    pub unsafe fn parse(mut self, opts: *const sb_option, count: usize, dim: i32) -> Result<Settings, (sb_status, String)> {
        let mut known = vec!["substeps", "pgs_iterations", "stabilization_iterations"];
        if !self.multibody {
            known.extend(["joint_frequency", "joint_damping_ratio"]);
        }
        known.extend(["contact_frequency", "static_contact_frequency", "contact_damping_ratio", "contact_recycling"]);
        if dim == 3 {
            known.push("friction_model");
        }
        let bad = |e: String| (SB_ERR_INVALID, format!("rapier: {e}"));
        for (name, value) in known_options("rapier", opts, count, &known)? {
            match name {
                "substeps" => self.substeps = substeps_value(value)?,
                "pgs_iterations" => self.pgs_iterations = option_count(name, value, 1, 1000).map_err(bad)?,
                "stabilization_iterations" => self.stabilization_iterations = option_count(name, value, 0, 1000).map_err(bad)?,
                "joint_frequency" => self.joint_frequency = option_number(name, value, 1e-6, 1e12).map_err(bad)?,
                "joint_damping_ratio" => self.joint_damping_ratio = option_number(name, value, 0.0, 1e6).map_err(bad)?,
                "contact_frequency" => self.contact_frequency = option_number(name, value, 1e-6, 1e12).map_err(bad)?,
                "static_contact_frequency" => self.static_contact_frequency = option_number(name, value, 1e-6, 1e12).map_err(bad)?,
                "contact_damping_ratio" => self.contact_damping_ratio = option_number(name, value, 0.0, 1e6).map_err(bad)?,
                "contact_recycling" => self.contact_recycling = option_count(name, value, 0, 1).map_err(bad)? == 1,
                _ => {
                    self.coulomb_friction = match value {
                        "coulomb" => true,
                        "simplified" => false,
                        _ => return Err(bad(format!("friction_model must be coulomb or simplified, not \"{value}\""))),
                    }
                }
            }
        }
        Ok(self)
    }
}

/// A tree edge of the joints: joint `joint` with its `child` body and its
/// `parent` (a body or SB_WORLD), found walking out from the world.
#[derive(Clone, Copy, Debug)]
struct Edge {
    joint: usize,
    child: u32,
    parent: u32,
}

/// The joints as a forest hanging from the world, in walking order (every
/// parent before its children), or the one-line reason it is not one.
fn tree(joints: &[sb_joint], n: usize) -> Result<Vec<Edge>, String> {
    let mut reached = vec![false; n];
    let mut used = vec![false; joints.len()];
    let mut order = Vec::with_capacity(joints.len());
    let mut frontier = vec![SB_WORLD];
    while let Some(node) = frontier.pop() {
        for (k, j) in joints.iter().enumerate() {
            if used[k] || (j.a != node && j.b != node) {
                continue;
            }
            used[k] = true;
            let other = if j.a == node { j.b } else { j.a };
            if other == SB_WORLD || reached[other as usize] {
                return Err(format!("rapier multibody: joints[{k}] closes a loop (reduced coordinates need a tree)"));
            }
            reached[other as usize] = true;
            order.push(Edge { joint: k, child: other, parent: node });
            frontier.push(other);
        }
    }
    if let Some(k) = used.iter().position(|u| !u) {
        return Err(format!("rapier multibody: joints[{k}] is in a group of bodies no joint ties to the world (a floating multibody is not mapped)"));
    }
    Ok(order)
}

/// Refuses what the rigid-body methods do not map and what is malformed:
/// a mix with particles or springs, a collider other than a plane, a joint
/// naming a missing body or one body twice.
///
/// # Safety
/// As for [`bodies`].
pub unsafe fn check_scene(s: &sb_scene, method: &str) -> Result<(), (sb_status, String)> {
    let n = bodies(s).len();
    if s.particle_count > 0 || s.spring_count > 0 {
        return Err((SB_ERR_UNSUPPORTED, "rapier: rigid bodies beside particles or springs are not mapped".into()));
    }
    if let Some(k) = colliders(s).iter().position(|c| c.type_ != SB_COLLIDER_PLANE) {
        let kind = if colliders(s)[k].type_ == SB_COLLIDER_SPHERE { "sphere" } else { "box" };
        let why = format!("method {method} cannot express colliders[{k}]: a {kind} collider (rapier's rigid bodies meet planes only)");
        return Err((SB_ERR_UNSUPPORTED, why));
    }
    for (i, b) in bodies(s).iter().enumerate() {
        if !matches!(b.shape.type_, SB_SHAPE_NONE | SB_SHAPE_SPHERE | SB_SHAPE_BOX | SB_SHAPE_CAPSULE) {
            return Err((SB_ERR_INVALID, format!("rapier: body {i} has an unknown shape type {}", b.shape.type_)));
        }
    }
    for (k, j) in joints(s).iter().enumerate() {
        let missing = |i: u32| i != SB_WORLD && i as usize >= n;
        if j.a == SB_WORLD || missing(j.a) || missing(j.b) {
            return Err((SB_ERR_INVALID, format!("rapier: joints[{k}] names a body that is not in the scene")));
        }
        if j.a == j.b {
            return Err((SB_ERR_INVALID, format!("rapier: joints[{k}] joins body {} to itself", j.a)));
        }
        if j.type_ != SB_JOINT_HINGE && j.type_ != SB_JOINT_BALL {
            return Err((SB_ERR_INVALID, format!("rapier: joints[{k}] has an unknown type {}", j.type_)));
        }
        let len = (j.axis[0] * j.axis[0] + j.axis[1] * j.axis[1] + j.axis[2] * j.axis[2]).sqrt();
        if j.type_ == SB_JOINT_HINGE && !(len > 0.0) {
            return Err((SB_ERR_INVALID, format!("rapier: joints[{k}] is a hinge with an axis of zero length")));
        }
    }
    Ok(())
}

/// The code both dimensions share; each gives `rapier`, `to_vector`,
/// `pose`, `read_pose`, `angvel`, `read_angvel`, `mass_properties`,
/// `gyroscopic`, `joint_rotation`, `joint_axes`, `joint_dofs`, `shape`
/// and `friction_model`.
macro_rules! rigid_world {
    () => {
        use super::{check_scene, tree, Edge, Settings};
        use rapier::prelude::*;
        use stepbench_abi::*;

        /// The contact parameters of every rigid-body method, each set
        /// explicitly (Rapier 0.36.1's default in the comment where it differs).
        fn contact_parameters(p: &mut IntegrationParameters, set: &Settings) {
            p.contact_softness = SpringCoefficients::new(set.contact_frequency, set.contact_damping_ratio);
            p.static_contact_softness = SpringCoefficients::new(set.static_contact_frequency, set.contact_damping_ratio);
            p.normalized_max_corrective_velocity = 3.0; // m/s, the push-out cap
            p.normalized_prediction_distance = 0.02; // m: speculative contacts
            p.normalized_allowed_linear_error = 0.005; // m: CCD standoff only (no dead zone in 0.36.1)
            p.length_unit = 1.0;
            p.warmstart_coefficient = 1.0;
            p.friction_in_bias_pass = false;
            p.contact_recycling = set.contact_recycling; // Rapier's default true: points and lever arms frozen until 0.05 m of motion
            p.normalized_contact_recycle_distance = 0.05; // m
            p.max_ccd_substeps = 0; // no CCD, the automatic one included
            friction_model(p, set.coulomb_friction); // Coulomb (default Simplified)
        }

        /// The scene's mu and e with the Average rule (Rapier's default, set):
        /// equal on both sides, the pair gets the scene's.
        fn surface(collider: ColliderBuilder, contact: &sb_contact_params) -> ColliderBuilder {
            collider
                .friction(contact.friction)
                .restitution(contact.restitution)
                .friction_combine_rule(CoefficientCombineRule::Average)
                .restitution_combine_rule(CoefficientCombineRule::Average)
                .contact_skin(0.0)
        }

        /// Each body's shape as a density-0 collider at its centre (bodies
        /// meet each other only with `contact.pairs`) and each plane as a
        /// fixed body's half-space.
        ///
        /// # Safety
        /// As for `Bodies::new`.
        unsafe fn add_contacts(world: &mut PhysicsWorld, handles: &[RigidBodyHandle], s: &sb_scene) {
            let others = if s.contact.pairs != 0 { Group::GROUP_1 | Group::GROUP_2 } else { Group::GROUP_2 };
            let moving = InteractionGroups::new(Group::GROUP_1, others, InteractionTestMode::And);
            let fixed = InteractionGroups::new(Group::GROUP_2, Group::GROUP_1, InteractionTestMode::And);
            for (b, h) in bodies(s).iter().zip(handles) {
                if let Some(c) = shape(&b.shape) {
                    let c = surface(c, &s.contact).density(0.0).collision_groups(moving);
                    world.insert_collider(c, Some(*h));
                }
            }
            for c in colliders(s) {
                let at: Vec<f64> = c.normal.iter().map(|n| n * c.offset).collect();
                let plane = ColliderBuilder::new(SharedShape::halfspace(to_vector(&c.normal)));
                let body = RigidBodyBuilder::fixed().translation(to_vector(&at));
                world.insert(body, surface(plane, &s.contact).collision_groups(fixed));
            }
        }

        /// A scene of rigid bodies and joints as one Rapier world.
        pub struct Bodies {
            world: PhysicsWorld,
            handles: Vec<RigidBodyHandle>,
        }

        impl Bodies {
            /// # Safety
            /// `scene` is a scene the host passed to `create`.
            pub unsafe fn new(scene: *const sb_scene, method: &str, set: Settings) -> Result<Bodies, (sb_status, String)> {
                let s = &*scene;
                check_scene(s, method)?;
                let mut world = PhysicsWorld::default();
                world.gravity = to_vector(&s.gravity);
                let p = &mut world.integration_parameters;
                p.num_solver_iterations = set.substeps;
                p.num_internal_pgs_iterations = set.pgs_iterations;
                p.num_internal_stabilization_iterations = set.stabilization_iterations;
                p.normalized_max_linear_velocity = 1e30; // the default caps speeds at 400 m/s
                contact_parameters(p, &set);
                let handles: Vec<RigidBodyHandle> = bodies(s)
                    .iter()
                    .map(|b| {
                        let body = RigidBodyBuilder::dynamic()
                            .pose(pose(&b.x, &b.q))
                            .linvel(to_vector(&b.v))
                            .angvel(angvel(&b.omega))
                            .additional_mass_properties(mass_properties(b))
                            .can_sleep(false)
                            .linear_damping(0.0)
                            .angular_damping(0.0)
                            .allow_fast_rotation(true);
                        world.insert_body(gyroscopic(body, set.gyroscopic))
                    })
                    .collect();
                if s.collider_count > 0 || s.contact.pairs != 0 {
                    add_contacts(&mut world, &handles, s);
                }
                let ground = world.insert_body(RigidBodyBuilder::fixed());
                let js = joints(s);
                let edges = if set.multibody {
                    tree(js, handles.len()).map_err(|e| (SB_ERR_UNSUPPORTED, e))?
                } else {
                    js.iter().enumerate().map(|(k, j)| Edge { joint: k, child: j.a, parent: j.b }).collect()
                };
                let handle = |i: u32| if i == SB_WORLD { ground } else { handles[i as usize] };
                let softness = SpringCoefficients::new(set.joint_frequency, set.joint_damping_ratio);
                let mut links = Vec::with_capacity(edges.len());
                for e in &edges {
                    let j = &js[e.joint];
                    let (parent, child) = (handle(e.parent), handle(e.child));
                    let frame = Pose::from_parts(to_vector(&j.anchor), joint_rotation(j));
                    let joint = GenericJointBuilder::new(joint_axes(j))
                        .local_frame1(world.bodies[parent].position().inverse() * frame)
                        .local_frame2(world.bodies[child].position().inverse() * frame)
                        .contacts_enabled(false)
                        .softness(softness)
                        .build();
                    if set.multibody {
                        let h = world.insert_multibody_joint(parent, child, joint).ok_or_else(|| {
                            (SB_ERR_UNSUPPORTED, format!("rapier multibody: joints[{}] was refused by MultibodyJointSet", e.joint))
                        })?;
                        links.push(h);
                    } else {
                        world.insert_impulse_joint(parent, child, joint);
                    }
                }
                if set.multibody {
                    start_multibodies(&mut world, &edges, &links, js, s);
                }
                Ok(Bodies { world, handles })
            }

            pub fn body_count(&self) -> usize {
                self.handles.len()
            }

            /// Each body's COM position and velocity, q of its body frame and
            /// world angular velocity.
            pub fn read(&self, out: &mut [sb_body_state]) {
                for (o, h) in out.iter_mut().zip(&self.handles) {
                    let body = &self.world.bodies[*h];
                    (o.x, o.q) = read_pose(body.position());
                    let v = body.linvel();
                    o.v = [0.0; 3];
                    for d in 0..DIM {
                        o.v[d] = v[d];
                    }
                    o.omega = read_angvel(body.angvel());
                }
            }

            /// One Rapier step of h (its substeps inside).
            pub fn step(&mut self, h: f64) -> Result<(), String> {
                self.world.integration_parameters.dt = h;
                self.world.step();
                for (i, handle) in self.handles.iter().enumerate() {
                    let body = &self.world.bodies[*handle];
                    if !body.position().is_finite() || !read_angvel(body.angvel()).iter().all(|w| w.is_finite()) {
                        return Err(format!("rapier: body {i} is not finite after a step of {h} s"));
                    }
                }
                Ok(())
            }
        }

        /// The multibodies' state at t = 0: their links' poses from the joint
        /// coordinates (zero: the frames match the scene), joint damping 0,
        /// and each joint's rate from the scene's body velocities, child
        /// minus parent angular velocity in the joint's frame (the columns of
        /// Rapier's joint jacobian: the hinge's axis, the ball's world axes).
        unsafe fn start_multibodies(
            world: &mut PhysicsWorld,
            edges: &[Edge],
            links: &[MultibodyJointHandle],
            js: &[sb_joint],
            s: &sb_scene,
        ) {
            let omega = |i: u32| if i == SB_WORLD { [0.0; 3] } else { bodies(s)[i as usize].omega };
            for h in links {
                if let Some((mb, _)) = world.multibody_joints.get_mut(*h) {
                    mb.forward_kinematics(&world.bodies, true);
                    mb.damping_mut().fill(0.0);
                }
            }
            for (e, h) in edges.iter().zip(links) {
                let (wa, wb) = (omega(e.child), omega(e.parent));
                let rel = [wa[0] - wb[0], wa[1] - wb[1], wa[2] - wb[2]];
                let rates = joint_dofs(&js[e.joint], rel);
                if let Some((mb, id)) = world.multibody_joints.get_mut(*h) {
                    let at = mb.link(id).map(|l| l.assembly_id()).unwrap_or(0);
                    let mut u = mb.generalized_velocity_mut();
                    for (k, r) in rates.iter().enumerate() {
                        u[at + k] = *r;
                    }
                }
            }
            for h in links {
                if let Some((mb, _)) = world.multibody_joints.get_mut(*h) {
                    mb.forward_kinematics(&world.bodies, false);
                    mb.update_rigid_bodies(&mut world.bodies, false);
                }
            }
        }
    };
}

/// Rapier 2-D: rotation about z by the angle a, q = (cos a/2, 0, 0, sin a/2).
pub mod d2 {
    use rapier2d_f64 as rapier;
    use rapier::math::{AngVector, Pose, Rotation, Vector};
    use rapier::prelude::{ColliderBuilder, JointAxesMask, MassProperties, RigidBodyBuilder};
    const DIM: usize = 2;
    fn to_vector(a: &[f64]) -> Vector {
        Vector::new(a[0], a[1])
    }
    fn pose(x: &[f64; 3], q: &[f64; 4]) -> Pose {
        Pose::from_parts(to_vector(x), Rotation::from_angle(2.0 * q[3].atan2(q[0])))
    }
    fn read_pose(p: &Pose) -> ([f64; 3], [f64; 4]) {
        let a = p.rotation.angle();
        ([p.translation.x, p.translation.y, 0.0], [(0.5 * a).cos(), 0.0, 0.0, (0.5 * a).sin()])
    }
    fn angvel(w: &[f64; 3]) -> AngVector {
        w[2]
    }
    fn read_angvel(w: AngVector) -> [f64; 3] {
        [0.0, 0.0, w]
    }
    fn mass_properties(b: &stepbench_abi::sb_body) -> MassProperties {
        MassProperties::new(Vector::ZERO, b.mass, b.inertia[2])
    }
    /// No gyroscopic term in 2-D.
    fn gyroscopic(body: RigidBodyBuilder, _on: bool) -> RigidBodyBuilder {
        body
    }
    fn joint_rotation(_j: &stepbench_abi::sb_joint) -> Rotation {
        Rotation::identity()
    }
    /// A hinge and a ball are the same pin in the plane.
    fn joint_axes(_j: &stepbench_abi::sb_joint) -> JointAxesMask {
        JointAxesMask::LOCKED_REVOLUTE_AXES
    }
    fn joint_dofs(_j: &stepbench_abi::sb_joint, rel: [f64; 3]) -> Vec<f64> {
        vec![rel[2]]
    }
    /// A body's shape in its plane (a box's x and y half sides).
    fn shape(sh: &stepbench_abi::sb_shape) -> Option<ColliderBuilder> {
        use stepbench_abi::{SB_SHAPE_BOX, SB_SHAPE_CAPSULE, SB_SHAPE_SPHERE};
        match sh.type_ {
            SB_SHAPE_SPHERE => Some(ColliderBuilder::ball(sh.radius)),
            SB_SHAPE_BOX => Some(ColliderBuilder::cuboid(sh.half_extents[0], sh.half_extents[1])),
            SB_SHAPE_CAPSULE => Some(ColliderBuilder::capsule_y(sh.half_length, sh.radius)),
            _ => None,
        }
    }
    /// 2-D has one tangent a contact point: no friction model to choose.
    fn friction_model(_p: &mut rapier::prelude::IntegrationParameters, _coulomb: bool) {}
    rigid_world!();
}

/// Rapier 3-D: q (w, x, y, z) is glam's (x, y, z, w).
pub mod d3 {
    use rapier3d_f64 as rapier;
    use rapier::math::{AngVector, Pose, Rotation, Vector};
    use rapier::prelude::{ColliderBuilder, FrictionModel, IntegrationParameters, JointAxesMask, MassProperties, RigidBodyBuilder};
    use stepbench_abi::{sb_body, sb_joint, sb_shape, SB_JOINT_HINGE, SB_SHAPE_BOX, SB_SHAPE_CAPSULE, SB_SHAPE_SPHERE};
    const DIM: usize = 3;
    fn to_vector(a: &[f64]) -> Vector {
        Vector::new(a[0], a[1], a[2])
    }
    fn rotation(q: &[f64; 4]) -> Rotation {
        Rotation::from_xyzw(q[1], q[2], q[3], q[0]).normalize()
    }
    fn pose(x: &[f64; 3], q: &[f64; 4]) -> Pose {
        Pose::from_parts(to_vector(x), rotation(q))
    }
    fn read_pose(p: &Pose) -> ([f64; 3], [f64; 4]) {
        let (t, r) = (p.translation, p.rotation);
        ([t.x, t.y, t.z], [r.w, r.x, r.y, r.z])
    }
    fn angvel(w: &[f64; 3]) -> AngVector {
        to_vector(w)
    }
    fn read_angvel(w: AngVector) -> [f64; 3] {
        [w.x, w.y, w.z]
    }
    /// The principal moments in the principal frame `inertia_frame` of the body.
    fn mass_properties(b: &sb_body) -> MassProperties {
        MassProperties::with_principal_inertia_frame(Vector::ZERO, b.mass, to_vector(&b.inertia), rotation(&b.inertia_frame))
    }
    fn gyroscopic(body: RigidBodyBuilder, on: bool) -> RigidBodyBuilder {
        body.gyroscopic_forces_enabled(on)
    }
    /// The joint frame's x axis on a hinge's axis (Rapier's revolute joint
    /// turns about local x); the identity for a ball.
    fn joint_rotation(j: &sb_joint) -> Rotation {
        if j.type_ != SB_JOINT_HINGE {
            return Rotation::IDENTITY;
        }
        Rotation::from_rotation_arc(Vector::X, to_vector(&j.axis).normalize())
    }
    fn joint_axes(j: &sb_joint) -> JointAxesMask {
        if j.type_ == SB_JOINT_HINGE { JointAxesMask::LOCKED_REVOLUTE_AXES } else { JointAxesMask::LOCKED_SPHERICAL_AXES }
    }
    /// The joint's rates from the relative angular velocity (world): along
    /// the hinge's axis; a ball's three in its (world-aligned) frame.
    fn joint_dofs(j: &sb_joint, rel: [f64; 3]) -> Vec<f64> {
        if j.type_ != SB_JOINT_HINGE {
            return rel.to_vec();
        }
        let a = to_vector(&j.axis).normalize();
        vec![a.x * rel[0] + a.y * rel[1] + a.z * rel[2]]
    }
    /// A body's shape: ball, cuboid of its half sides, capsule along its y axis.
    fn shape(sh: &sb_shape) -> Option<ColliderBuilder> {
        match sh.type_ {
            SB_SHAPE_SPHERE => Some(ColliderBuilder::ball(sh.radius)),
            SB_SHAPE_BOX => Some(ColliderBuilder::cuboid(sh.half_extents[0], sh.half_extents[1], sh.half_extents[2])),
            SB_SHAPE_CAPSULE => Some(ColliderBuilder::capsule_y(sh.half_length, sh.radius)),
            _ => None,
        }
    }
    fn friction_model(p: &mut IntegrationParameters, coulomb: bool) {
        p.friction_model = if coulomb { FrictionModel::Coulomb } else { FrictionModel::Simplified };
    }
    rigid_world!();
}
