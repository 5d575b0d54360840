// Pair queries on parry's BVH, the tree Rapier's broad phase (BroadPhaseBvh)
// keeps its colliders in; included by lib.rs into `mod d2` and `mod d3`
// with `rapier`, `DIM` and `to_vector`. Boxes are exact in f64, so the
// tree's candidates hold every overlapping pair; the exact test keeps them.
use rapier::parry::bounding_volume::Aabb;
use rapier::parry::partitioning::{Bvh, BvhBuildStrategy, BvhWorkspace};

/// How the tree is made: built from all the boxes at once with a strategy,
/// or by inserting them one by one (as the broad phase adds colliders).
pub enum Build {
    Strategy(BvhBuildStrategy),
    Insert,
}

pub fn pairs(build: Build, centers: &[f64], radii: &[f64], sink: &mut stepbench_abi::PairSink) -> (u64, u64) {
    let t0 = stepbench_abi::now_ns();
    let n = radii.len();
    let boxes: Vec<Aabb> = (0..n)
        .map(|i| {
            let (mut lo, mut hi) = ([0.0; 3], [0.0; 3]);
            for d in 0..DIM {
                lo[d] = centers[i * DIM + d] - radii[i];
                hi[d] = centers[i * DIM + d] + radii[i];
            }
            Aabb::new(to_vector(&lo), to_vector(&hi))
        })
        .collect();
    let tree = match build {
        Build::Strategy(strategy) => Bvh::from_leaves(strategy, &boxes),
        Build::Insert => {
            let mut tree = Bvh::new();
            for (i, b) in boxes.iter().enumerate() {
                tree.insert(*b, i as u32);
            }
            tree
        }
    };
    let t1 = stepbench_abi::now_ns();
    let mut workspace = BvhWorkspace::default();
    tree.traverse_bvtt_single_tree::<false>(&mut workspace, &mut |a, b| {
        sink.offer(centers, radii, DIM, a as usize, b as usize);
    });
    (t1 - t0, stepbench_abi::now_ns() - t1)
}
