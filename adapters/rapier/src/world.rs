// One Rapier world of one dimension, included by lib.rs into `mod d2` and
// `mod d3`, which give it `rapier` (rapier2d_f64 or rapier3d_f64), `DIM`,
// `to_vector` and `cuboid`.
use rapier::prelude::*;
use stepbench_abi::*;

/// A scene as Rapier bodies: each particle a dynamic body without a
/// collider (mass `additional_mass`, rotations locked, never asleep, no
/// damping), a pinned one a fixed body; springs as the adapter's forces
/// (`forces`) or as SpringJoints (`spring_joint`), drag as a force.
/// In a scene with contacts each particle also carries a ball collider of
/// its radius (density 0: its mass stays the scene's) and each static
/// collider is a fixed body's half-space, ball or cuboid; every collider
/// has the scene's restitution and friction and Rapier's Average combine
/// rule, so the pair's coefficient is the scene's. Particles touch each
/// other only with `contact.pairs` (collision groups).
pub struct World {
    world: PhysicsWorld,
    bodies: Vec<RigidBodyHandle>,
    scene: *const sb_scene,
    native_springs: bool,
    x: Vec<f64>,
    v: Vec<f64>,
    f: Vec<f64>,
}

/// The scene's restitution and friction on a collider, combined by averaging
/// (Rapier's default, stated): equal on both sides, the pair gets the scene's.
fn surface(collider: ColliderBuilder, contact: &sb_contact_params) -> ColliderBuilder {
    collider
        .restitution(contact.restitution)
        .friction(contact.friction)
        .restitution_combine_rule(CoefficientCombineRule::Average)
        .friction_combine_rule(CoefficientCombineRule::Average)
}

/// # Safety
/// As for [`World::new`].
unsafe fn add_contacts(world: &mut PhysicsWorld, bodies: &[RigidBodyHandle], s: &sb_scene) {
    let others = if s.contact.pairs != 0 { Group::GROUP_1 | Group::GROUP_2 } else { Group::GROUP_2 };
    let moving = InteractionGroups::new(Group::GROUP_1, others, InteractionTestMode::And);
    let fixed = InteractionGroups::new(Group::GROUP_2, Group::GROUP_1, InteractionTestMode::And);
    for (i, part) in particles(s).iter().enumerate() {
        let ball = surface(ColliderBuilder::ball(part.radius), &s.contact).density(0.0).collision_groups(moving);
        world.insert_collider(ball, Some(bodies[i]));
    }
    for c in colliders(s) {
        let (shape, at) = match c.type_ {
            SB_COLLIDER_PLANE => {
                let at = [c.normal[0] * c.offset, c.normal[1] * c.offset, c.normal[2] * c.offset];
                (ColliderBuilder::new(SharedShape::halfspace(to_vector(&c.normal))), at)
            }
            SB_COLLIDER_SPHERE => (ColliderBuilder::ball(c.radius), c.center),
            _ => {
                let mut half = [0.0; 3];
                let mut centre = [0.0; 3];
                for d in 0..DIM {
                    half[d] = 0.5 * (c.max[d] - c.min[d]);
                    centre[d] = 0.5 * (c.max[d] + c.min[d]);
                }
                (cuboid(&half), centre)
            }
        };
        let body = RigidBodyBuilder::fixed().translation(to_vector(&at));
        world.insert(body, surface(shape, &s.contact).collision_groups(fixed));
    }
}

impl World {
    /// # Safety
    /// `scene` stays alive and unchanged until the world is dropped.
    pub unsafe fn new(scene: *const sb_scene, native_springs: bool, substeps: usize) -> World {
        let s = &*scene;
        let mut world = PhysicsWorld::default();
        world.gravity = to_vector(&s.gravity);
        let p = &mut world.integration_parameters;
        p.num_solver_iterations = substeps; // Rapier's substeps (default 4)
        p.normalized_max_linear_velocity = 1e30; // the default caps speeds at 400 m/s
        p.max_ccd_substeps = 0; // no automatic CCD
        let mut bodies = Vec::with_capacity(s.particle_count);
        for part in particles(s) {
            let body = if part.fixed != 0 {
                RigidBodyBuilder::fixed()
            } else {
                RigidBodyBuilder::dynamic()
                    .additional_mass(part.mass)
                    .lock_rotations()
                    .can_sleep(false)
                    .linear_damping(0.0)
                    .angular_damping(0.0)
                    .linvel(to_vector(&part.v))
            };
            bodies.push(world.insert_body(body.translation(to_vector(&part.x))));
        }
        if s.collider_count > 0 || s.contact.pairs != 0 {
            add_contacts(&mut world, &bodies, s);
        }
        if native_springs {
            for sp in springs(s) {
                let joint = SpringJointBuilder::new(sp.rest, sp.k, sp.damping);
                world.insert_impulse_joint(bodies[sp.a as usize], bodies[sp.b as usize], joint);
            }
        }
        let n = s.particle_count * DIM;
        World { world, bodies, scene, native_springs, x: vec![0.0; n], v: vec![0.0; n], f: vec![0.0; n] }
    }

    pub fn particle_count(&self) -> usize {
        self.bodies.len()
    }

    /// Positions and velocities, DIM numbers per particle.
    pub fn read(&self, x: &mut [f64], v: &mut [f64]) {
        for (i, handle) in self.bodies.iter().enumerate() {
            let body = &self.world.bodies[*handle];
            let (p, w) = (body.translation(), body.linvel());
            for d in 0..DIM {
                x[i * DIM + d] = p[d];
                v[i * DIM + d] = w[d];
            }
        }
    }

    /// One Rapier step of h with this step's forces, computed from the state
    /// at its start (so with substeps they are held over the whole step).
    ///
    /// # Safety
    /// The scene given to `new` is still alive.
    pub unsafe fn step(&mut self, h: f64) -> Result<(), String> {
        let s = &*self.scene;
        if needs_adapter_forces(s, self.native_springs) {
            let (mut x, mut v) = (std::mem::take(&mut self.x), std::mem::take(&mut self.v));
            self.read(&mut x, &mut v);
            adapter_forces(s, self.native_springs, &x, &v, &mut self.f);
            (self.x, self.v) = (x, v);
            for (i, handle) in self.bodies.iter().enumerate() {
                let body = &mut self.world.bodies[*handle];
                body.reset_forces(false);
                body.add_force(to_vector(&self.f[i * DIM..]), true);
            }
        }
        self.world.integration_parameters.dt = h;
        self.world.step();
        for handle in &self.bodies {
            let p = self.world.bodies[*handle].translation();
            if !(0..DIM).all(|d| p[d].is_finite()) {
                return Err(format!("rapier: non-finite position after a step of {h} s"));
            }
        }
        Ok(())
    }
}
