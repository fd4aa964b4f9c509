//! `dh_builder`: arbitrary DH tables (a, α, d, θ including NaN, ±inf, 1e300, subnormals;
//! revolute or prismatic; limits; inertias) → `Model::from_dh` (standard or modified,
//! optional base and tool transforms, possibly not rigid), and an arbitrary sequence of
//! `ChainBuilder` calls (joints with any placement and axis, limits, passive properties,
//! bodies and frames on any joint index, tip, tool, gravity, strict; in any order) →
//! `build()`. Checks: building never panics; a built model passes `check_consistency`;
//! then every algorithm runs once on a fuzzed state ([`limbkin_fuzz::exercise`]), with
//! finite `Ok` outputs required when all the numbers are moderate.
#![no_main]

use arbitrary::Arbitrary;
use libfuzzer_sys::fuzz_target;
use limbkin_core::model::{frame::FrameKind, JointDynamics};
use limbkin_core::spatial::rotation::rpy_to_matrix;
use limbkin_core::{
    ChainBuilder, DhConvention, DhJoint, Inertia, JointKind, JointLimits, Model, SE3,
};
use limbkin_fuzz::{all_moderate, exercise, Num, State};
use nalgebra::{Matrix3, Vector3};

#[derive(Arbitrary, Debug)]
struct Input {
    rows: Vec<Row>,
    modified: bool,
    base: Option<Pose>,
    tool: Option<Pose>,
    ops: Vec<Op>,
    /// Passive properties set on joint `k % dof` after building.
    set_dynamics: Option<(u8, [Num; 5])>,
    state: State,
}

#[derive(Arbitrary, Debug)]
struct Row {
    prismatic: bool,
    a_alpha_d_theta: [Num; 4],
    limits: Option<[Num; 4]>,
    inertia: Option<BodyInertia>,
    name: Option<u8>,
}

#[derive(Arbitrary, Debug)]
struct BodyInertia {
    mass: Num,
    com: [Num; 3],
    /// `ixx ixy ixz iyy iyz izz`.
    rotational: [Num; 6],
}

/// A transform from xyz + roll-pitch-yaw, or a raw (possibly non-rigid) 3×3 + xyz.
#[derive(Arbitrary, Debug)]
enum Pose {
    Rpy([Num; 3], [Num; 3]),
    Raw([Num; 9], [Num; 3]),
}

#[derive(Arbitrary, Debug)]
enum Op {
    Joint {
        name: u8,
        prismatic: bool,
        placement: Pose,
        axis: [Num; 3],
    },
    Limits([Num; 4]),
    Dynamics(Num, Num),
    Armature(Num),
    Spring(Num, Num),
    Body {
        parent: Option<u8>,
        name: u8,
        inertia: BodyInertia,
    },
    Frame {
        parent: Option<u8>,
        name: u8,
        placement: Pose,
    },
    Tip(u8),
    Tool(Pose),
    Gravity([Num; 3]),
    Strict(bool),
}

/// Collects whether every number used is moderate while converting.
struct Numbers(bool);

impl Numbers {
    fn get<const N: usize>(&mut self, xs: &[Num; N]) -> [f64; N] {
        self.0 &= all_moderate(xs);
        xs.map(|x| x.0)
    }

    fn pose(&mut self, p: &Pose) -> SE3<f64> {
        match p {
            Pose::Rpy(xyz, rpy) => {
                let [r, p, y] = self.get(rpy);
                SE3::new(rpy_to_matrix(r, p, y), Vector3::from(self.get(xyz)))
            }
            Pose::Raw(m, xyz) => SE3::new(
                Matrix3::from_row_slice(&self.get(m)),
                Vector3::from(self.get(xyz)),
            ),
        }
    }

    fn inertia(&mut self, b: &BodyInertia) -> Inertia<f64> {
        let [m] = self.get(&[b.mass]);
        let [xx, xy, xz, yy, yz, zz] = self.get(&b.rotational);
        let rotational = Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz);
        Inertia::new(m, Vector3::from(self.get(&b.com)), rotational)
    }

    fn limits(&mut self, l: &[Num; 4]) -> JointLimits<f64> {
        let [lower, upper, velocity, effort] = self.get(l);
        JointLimits {
            lower,
            upper,
            velocity,
            effort,
        }
    }
}

fn kind(prismatic: bool) -> JointKind {
    if prismatic {
        JointKind::Prismatic
    } else {
        JointKind::Revolute
    }
}

fn dh_model(input: &Input, nums: &mut Numbers) -> limbkin_core::Result<Model<f64>> {
    let mut rows = Vec::new();
    for r in input.rows.iter().take(10) {
        let [a, alpha, d, theta] = nums.get(&r.a_alpha_d_theta);
        let mut row = DhJoint::from_row(kind(r.prismatic), [a, alpha, d, theta]);
        if let Some(l) = &r.limits {
            row = row.with_limits(nums.limits(l));
        }
        if let Some(b) = &r.inertia {
            row = row.with_inertia(nums.inertia(b));
        }
        if let Some(k) = r.name {
            row = row.named(&format!("j{}", k % 4));
        }
        rows.push(row);
    }
    let convention = if input.modified {
        DhConvention::Modified
    } else {
        DhConvention::Standard
    };
    let base = input.base.as_ref().map(|p| nums.pose(p));
    let tool = input.tool.as_ref().map(|p| nums.pose(p));
    Model::from_dh(&rows, convention, base, tool)
}

fn chain_model(ops: &[Op], nums: &mut Numbers) -> limbkin_core::Result<Model<f64>> {
    let mut b = ChainBuilder::<f64>::new();
    let mut joints = 0;
    for op in ops.iter().take(24) {
        b = match op {
            Op::Joint {
                name,
                prismatic,
                placement,
                axis,
            } => {
                joints += 1;
                let (placement, axis) = (nums.pose(placement), Vector3::from(nums.get(axis)));
                b.joint(&format!("j{}", name % 8), kind(*prismatic), placement, axis)
            }
            Op::Limits(l) => b.limits(nums.limits(l)),
            Op::Dynamics(d, f) => {
                let [d, f] = nums.get(&[*d, *f]);
                b.dynamics(d, f)
            }
            Op::Armature(a) => b.armature(nums.get(&[*a])[0]),
            Op::Spring(k, r) => {
                let [k, r] = nums.get(&[*k, *r]);
                b.spring(k, r)
            }
            Op::Body {
                parent,
                name,
                inertia,
            } => {
                let (name, inertia) = (format!("b{}", name % 8), nums.inertia(inertia));
                match parent {
                    // any index, also past the last joint (an error to report, not a panic)
                    Some(p) => b.body_on(usize::from(*p) % (joints + 2), &name, inertia),
                    None => b.body(&name, inertia),
                }
            }
            Op::Frame {
                parent,
                name,
                placement,
            } => {
                let (name, placement) = (format!("f{}", name % 8), nums.pose(placement));
                match parent {
                    Some(p) => {
                        let parent = usize::from(*p) % (joints + 2);
                        b.frame_on(&name, parent, placement, FrameKind::User)
                    }
                    None => b.frame(&name, placement),
                }
            }
            Op::Tip(name) => b.tip(&format!("f{}", name % 8)),
            Op::Tool(p) => b.tool(nums.pose(p)),
            Op::Gravity(g) => b.gravity(Vector3::from(nums.get(g))),
            Op::Strict(s) => b.strict(*s),
        };
    }
    b.build()
}

fn run(model: limbkin_core::Result<Model<f64>>, input: &Input, mut nums: Numbers) {
    let mut model = match model {
        Ok(m) => m,
        Err(e) => return drop(e.to_string()),
    };
    if let Some((k, d)) = &input.set_dynamics {
        let [damping, friction, armature, stiffness, rest_position] = nums.get(d);
        let d = JointDynamics {
            damping,
            friction,
            armature,
            stiffness,
            rest_position,
        };
        if let Err(e) = model.set_joint_dynamics(usize::from(*k) % model.dof(), d) {
            drop(e.to_string());
        }
    }
    exercise(&model, &input.state, nums.0);
}

fuzz_target!(|input: Input| {
    let mut nums = Numbers(true);
    let dh = dh_model(&input, &mut nums);
    run(dh, &input, nums);
    let mut nums = Numbers(true);
    let chain = chain_model(&input.ops, &mut nums);
    run(chain, &input, nums);
});
