//! URDF → [`Model`] through `urdf-rs` (feature `urdf`).
//!
//! The chain runs from `base` (default: the root link) to `tip` (default: the single leaf
//! below `base`). Joint `k`'s frame is its child link's frame (URDF's convention), so
//! `li_m_i = T0(c_{k-1})⁻¹ · T0(c_k)` where `T0` are link poses with every joint at 0.
//! Every link becomes a named frame on the nearest chain link above it. Every link carried
//! rigidly by a chain link — behind fixed joints, or in a sub-tree behind movable joints
//! that are not on the chain (frozen at 0) — adds its inertia to that chain link, as
//! Pinocchio's `buildReducedModel(model, joints_not_on_chain, neutral(model))` does.

use crate::error::{Error, Result};
use crate::model::builder::ChainBuilder;
use crate::model::diagnostics::{Diagnostic, DiagnosticKind};
use crate::model::frame::FrameKind;
use crate::model::joint::JointKind;
use crate::model::limits::JointLimits;
use crate::model::name::Name;
use crate::model::Model;
use crate::spatial::{inertia::Inertia, rotation::rpy_to_matrix, se3::SE3};
use std::collections::HashMap;
use std::format;
use std::string::String;
use std::vec::Vec;

use nalgebra::{Matrix3, Vector3};

mod prepass;
pub use prepass::UrdfLimits;
use prepass::{prepare, Lines};

/// Which chain to take out of a URDF, and how strictly to check it.
#[derive(Clone, Debug, Default)]
pub struct UrdfOptions {
    /// Base link (default: the root link).
    pub base: Option<String>,
    /// Tip link (default: the single leaf below the base).
    pub tip: Option<String>,
    /// Turn warnings (doubtful inertias of links the chain carries, a revolute or
    /// prismatic joint without `<limit>`) into errors.
    pub strict: bool,
    /// Bounds on the document (size, nesting, nodes, name and attribute lengths).
    pub limits: UrdfLimits,
}

pub(super) fn urdf_err(message: impl Into<String>, element: Option<String>) -> Error {
    Error::Urdf {
        message: message.into(),
        element,
    }
}

fn pose(p: &urdf_rs::Pose) -> SE3<f64> {
    let [r, pi, y] = p.rpy.0;
    SE3::new(rpy_to_matrix(r, pi, y), Vector3::from(p.xyz.0))
}

impl Model<f64> {
    /// Reads a URDF file (see [`Model::from_urdf_str`]).
    pub fn from_urdf_file(
        path: impl AsRef<std::path::Path>,
        options: &UrdfOptions,
    ) -> Result<Self> {
        let path = path.as_ref();
        let size = std::fs::metadata(path)
            .map_err(|e| urdf_err(format!("cannot read {}: {e}", path.display()), None))?
            .len();
        if size > options.limits.max_bytes as u64 {
            return Err(urdf_err(
                format!(
                    "{} has {size} bytes, more than max_bytes = {} (a limit of UrdfLimits / \
                     from_urdf(limits=...))",
                    path.display(),
                    options.limits.max_bytes
                ),
                None,
            ));
        }
        let xml = std::fs::read_to_string(path)
            .map_err(|e| urdf_err(format!("cannot read {}: {e}", path.display()), None))?;
        Self::from_urdf_str(&xml, options)
    }

    /// Builds the chain `options.base → options.tip` of a URDF document.
    ///
    /// # Example
    /// ```
    /// use limbkin_core::{Model, parse::urdf::UrdfOptions};
    /// let xml = r#"<robot name="one">
    ///   <link name="base"/> <link name="arm"/>
    ///   <joint name="j" type="continuous"><parent link="base"/><child link="arm"/>
    ///     <origin xyz="0 0 1"/><axis xyz="0 0 2"/></joint>
    /// </robot>"#;
    /// let model = Model::from_urdf_str(xml, &UrdfOptions::default()).unwrap();
    /// assert_eq!(model.dof(), 1);
    /// assert_eq!(model.joints()[0].axis.z, 1.0); // normalized
    /// assert!(model.joints()[0].limits.upper.is_infinite()); // continuous: one angle, no limits
    /// ```
    pub fn from_urdf_str(xml: &str, options: &UrdfOptions) -> Result<Self> {
        let prepared = prepare(xml, &options.limits)?;
        // urdf-rs is not panic-free on every malformed input; keep panics away from users
        let parsed = std::panic::catch_unwind(|| urdf_rs::read_from_string(&prepared.xml))
            .map_err(|_| urdf_err("the URDF parser failed on this document", None))?
            .map_err(|e| urdf_err(format!("malformed URDF: {e}"), None))?;
        build(&parsed, &prepared, options).map_err(|e| with_line(e, &prepared.lines))
    }
}

fn with_line(e: Error, lines: &Lines) -> Error {
    match e {
        Error::Urdf {
            message,
            element: Some(el),
        } => {
            let element = match lines.get(&el) {
                Some(line) => format!("{el} (line {line})"),
                None => el,
            };
            Error::Urdf {
                message,
                element: Some(element),
            }
        }
        Error::InvalidModel(mut e) => {
            // validation names the element as `joint "x"` / `link "x"`: add its line
            if let Some((kind, name)) = e.subject.element() {
                let key = format!("{kind} {:?}", name.as_str());
                e.line = lines.get(&key).map(|l| *l as usize);
            }
            Error::InvalidModel(e)
        }
        other => other,
    }
}

struct Tree<'a> {
    robot: &'a urdf_rs::Robot,
    link_index: HashMap<&'a str, usize>,
    /// For each link, the joint whose child it is.
    parent_joint: Vec<Option<usize>>,
    /// For each link, that joint's parent link.
    parent_link: Vec<Option<usize>>,
    children: Vec<Vec<usize>>,
}

impl<'a> Tree<'a> {
    fn new(robot: &'a urdf_rs::Robot) -> Result<Self> {
        let mut link_index = HashMap::new();
        for (i, l) in robot.links.iter().enumerate() {
            if link_index.insert(l.name.as_str(), i).is_some() {
                return Err(urdf_err(
                    "duplicate link name",
                    Some(format!("link {:?}", l.name)),
                ));
            }
        }
        if robot.links.is_empty() {
            return Err(urdf_err("the robot has no link", None));
        }
        let mut parent_joint = vec![None; robot.links.len()];
        let mut parent_link = vec![None; robot.links.len()];
        let mut children = vec![Vec::new(); robot.links.len()];
        let mut joint_names = HashMap::new();
        for (j, joint) in robot.joints.iter().enumerate() {
            let at = || Some(format!("joint {:?}", joint.name));
            if joint_names.insert(joint.name.as_str(), j).is_some() {
                return Err(urdf_err("duplicate joint name", at()));
            }
            let find = |name: &str, role: &str| {
                link_index
                    .get(name)
                    .copied()
                    .ok_or_else(|| urdf_err(format!("{role} link {name:?} does not exist"), at()))
            };
            let p = find(&joint.parent.link, "parent")?;
            let c = find(&joint.child.link, "child")?;
            if parent_joint[c].is_some() {
                return Err(urdf_err(
                    format!("link {:?} is the child of two joints", joint.child.link),
                    at(),
                ));
            }
            parent_joint[c] = Some(j);
            parent_link[c] = Some(p);
            children[p].push(c);
        }
        Ok(Self {
            robot,
            link_index,
            parent_joint,
            parent_link,
            children,
        })
    }

    fn link(&self, name: &str, role: &str) -> Result<usize> {
        self.link_index.get(name).copied().ok_or_else(|| {
            let names: Vec<&str> = self.robot.links.iter().map(|l| l.name.as_str()).collect();
            urdf_err(
                format!(
                    "{role} link {name:?} does not exist (links: {})",
                    names.join(", ")
                ),
                None,
            )
        })
    }

    /// Pose of every link relative to the root with all joints at 0, and the links in an
    /// order where each comes after its parent (fails on cycles or a forest).
    fn rest_poses(&self, root: usize) -> Result<(Vec<SE3<f64>>, Vec<usize>)> {
        let mut poses: Vec<Option<SE3<f64>>> = vec![None; self.robot.links.len()];
        poses[root] = Some(SE3::identity());
        let mut order = Vec::with_capacity(self.robot.links.len());
        let mut stack = vec![root];
        while let Some(l) = stack.pop() {
            order.push(l);
            for &c in &self.children[l] {
                let joint = &self.robot.joints[self.parent_joint[c].expect("child has a joint")];
                poses[c] = Some(poses[l].expect("visited").compose(&pose(&joint.origin)));
                stack.push(c);
            }
        }
        let poses = poses
            .into_iter()
            .enumerate()
            .map(|(i, p)| {
                p.ok_or_else(|| {
                    urdf_err(
                        "link is not connected to the root (several roots, or a cycle)",
                        Some(format!("link {:?}", self.robot.links[i].name)),
                    )
                })
            })
            .collect::<Result<_>>()?;
        Ok((poses, order))
    }
}

fn link_inertia(link: &urdf_rs::Link) -> Inertia<f64> {
    let i = &link.inertial.inertia;
    let rotational = Matrix3::new(
        i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
    );
    let origin = pose(&link.inertial.origin);
    let r = origin.rotation;
    Inertia::new(
        link.inertial.mass.value,
        origin.translation,
        r * rotational * r.transpose(),
    )
}

fn build(
    robot: &urdf_rs::Robot,
    prepared: &prepass::Prepared,
    options: &UrdfOptions,
) -> Result<Model<f64>> {
    let tree = Tree::new(robot)?;
    let roots: Vec<usize> = (0..robot.links.len())
        .filter(|&l| tree.parent_joint[l].is_none())
        .collect();
    let root = match roots.as_slice() {
        [r] => *r,
        [] => return Err(urdf_err("no root link (the joints form a cycle)", None)),
        many => {
            let names: Vec<&str> = many.iter().map(|&l| robot.links[l].name.as_str()).collect();
            return Err(urdf_err(
                format!("several root links: {}", names.join(", ")),
                None,
            ));
        }
    };
    let (t0, root_first) = tree.rest_poses(root)?;
    let base = match &options.base {
        Some(name) => tree.link(name, "base")?,
        None => root,
    };
    let tip = match &options.tip {
        Some(name) => tree.link(name, "tip")?,
        None => {
            let mut leaves = Vec::new();
            let mut stack = vec![base];
            while let Some(l) = stack.pop() {
                if tree.children[l].is_empty() {
                    leaves.push(l);
                }
                stack.extend(tree.children[l].iter().copied());
            }
            match leaves.as_slice() {
                [l] => *l,
                _ => {
                    let mut names: Vec<&str> = leaves
                        .iter()
                        .map(|&l| robot.links[l].name.as_str())
                        .collect();
                    names.sort_unstable();
                    return Err(urdf_err(
                        format!(
                            "several leaf links below {:?}; choose a tip among: {}",
                            robot.links[base].name,
                            names.join(", ")
                        ),
                        None,
                    ));
                }
            }
        }
    };
    // the path tip → base
    let mut path = Vec::new();
    let mut l = tip;
    while l != base {
        match tree.parent_joint[l] {
            Some(j) => path.push(j),
            None => {
                return Err(urdf_err(
                    format!(
                        "tip link {:?} is not below base link {:?}",
                        robot.links[tip].name, robot.links[base].name
                    ),
                    None,
                ))
            }
        }
        l = tree.parent_link[l].expect("a joint has a parent link");
    }
    path.reverse();
    // chain joints: movable joints on the path; `chain_link[k]` is the link carried by joint k
    let mut chain_link = vec![base];
    // gravity: the URDF root's -z (9.81 m/s²) in the base frame, the links above the base
    // at their rest pose (every joint at 0), as Pinocchio has it for the same sub-chain
    let gravity = t0[base].rotation.transpose() * Vector3::new(0.0, 0.0, -9.81);
    let mut b = ChainBuilder::new()
        .name(&robot.name)
        .base_name(&robot.links[base].name)
        .gravity(gravity)
        .strict(options.strict);
    for &j in &path {
        let joint = &robot.joints[j];
        let at = || Some(format!("joint {:?}", joint.name));
        let kind = match joint.joint_type {
            urdf_rs::JointType::Fixed => continue,
            urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => JointKind::Revolute,
            urdf_rs::JointType::Prismatic => JointKind::Prismatic,
            ref other => {
                return Err(urdf_err(
                    format!("joint type {other:?} is not supported on a serial chain"),
                    at(),
                ))
            }
        };
        let axis = Vector3::from(joint.axis.xyz.0);
        if !axis.iter().all(|a| a.is_finite()) || axis.norm() == 0.0 {
            return Err(urdf_err("the joint axis is zero or not finite", at()));
        }
        let child = tree.link_index[joint.child.link.as_str()];
        let parent_frame = *chain_link.last().expect("base is first");
        let placement = t0[parent_frame].inv_compose(&t0[child]);
        let lim = &joint.limit;
        b = b.joint(&joint.name, kind, placement, axis);
        if prepared.joints_without_limit.contains(&joint.name) {
            // no position, velocity or effort limit; the URDF spec requires <limit> for
            // revolute and prismatic joints (a continuous one may omit it): said
            b = b.limits(JointLimits::unbounded());
            if joint.joint_type != urdf_rs::JointType::Continuous {
                if options.strict {
                    return Err(urdf_err(
                        "a revolute or prismatic joint needs <limit> (URDF spec)",
                        at(),
                    ));
                }
                b = b.diagnostic(Diagnostic {
                    kind: DiagnosticKind::JointWithoutLimit,
                    link: Name::from(joint.name.as_str()),
                });
            }
        } else {
            let (lower, upper) = match joint.joint_type {
                urdf_rs::JointType::Continuous => (f64::NEG_INFINITY, f64::INFINITY),
                _ => (lim.lower, lim.upper),
            };
            b = b.limits(JointLimits {
                lower,
                upper,
                velocity: lim.velocity,
                effort: lim.effort,
            });
        }
        if let Some(d) = &joint.dynamics {
            b = b.dynamics(d.damping, d.friction);
        }
        chain_link.push(child);
    }
    // every link: the chain joint carrying it (nearest chain link at or above it; 0 when
    // it is not below the first chain link), and its pose in that joint's frame
    let chain_index: HashMap<usize, usize> = chain_link
        .iter()
        .enumerate()
        .map(|(k, &l)| (l, k))
        .collect();
    // parents before children, so each link's carrier is its own chain index or its
    // parent's carrier: one pass, linear in the number of links
    let mut carriers = vec![0usize; robot.links.len()];
    for &li in &root_first {
        carriers[li] = match chain_index.get(&li) {
            Some(&k) => k,
            None => tree.parent_link[li].map_or(0, |p| carriers[p]),
        };
    }
    for (li, link) in robot.links.iter().enumerate() {
        let carrier = carriers[li];
        let placement = t0[chain_link[carrier]].inv_compose(&t0[li]);
        if link.name != robot.links[base].name {
            b = b.frame_on(&link.name, carrier, placement, FrameKind::Link);
        }
        b = b.body_on(
            carrier,
            &link.name,
            link_inertia(link).transformed(&placement),
        );
    }
    b.tip(&robot.links[tip].name).build()
}
