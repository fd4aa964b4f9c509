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
use crate::model::frame::FrameKind;
use crate::model::joint::JointKind;
use crate::model::limits::JointLimits;
use crate::model::Model;
use crate::spatial::{inertia::Inertia, rotation::rpy_to_matrix, se3::SE3};
use std::collections::HashMap;
use std::format;
use std::string::String;
use std::vec::Vec;

use nalgebra::{Matrix3, Vector3};

/// Which chain to take out of a URDF, and how strictly to check it.
#[derive(Clone, Debug, Default)]
pub struct UrdfOptions {
    /// Base link (default: the root link).
    pub base: Option<String>,
    /// Tip link (default: the single leaf below the base).
    pub tip: Option<String>,
    /// Turn doubtful-inertia warnings into errors.
    pub strict: bool,
}

fn urdf_err(message: impl Into<String>, element: Option<String>) -> Error {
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
        let (kinematic_xml, lines) = strip_geometry(xml)?;
        // urdf-rs is not panic-free on every malformed input; keep panics away from users
        let parsed = std::panic::catch_unwind(|| urdf_rs::read_from_string(&kinematic_xml))
            .map_err(|_| urdf_err("the URDF parser failed on this document", None))?
            .map_err(|e| urdf_err(format!("malformed URDF: {e}"), None))?;
        build(&parsed, options).map_err(|e| with_line(e, &lines))
    }
}

/// Line of each `link "name"` / `joint "name"` element, for error messages.
type Lines = HashMap<String, u32>;

/// Checks the XML (errors carry line and column), records element lines, and removes the
/// `visual`, `collision`, `material`, `gazebo` and `transmission` elements: kinematics and
/// dynamics never read them, and urdf-rs rejects some vendor geometry (e.g. `<texture/>`).
fn strip_geometry(xml: &str) -> Result<(String, Lines)> {
    let doc = roxmltree::Document::parse(xml)
        .map_err(|e| urdf_err(format!("malformed XML: {e}"), None))?;
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        let pos = doc.text_pos_at(root.range().start);
        return Err(urdf_err(
            format!(
                "the root element is <{}>, expected <robot> (line {})",
                root.tag_name().name(),
                pos.row
            ),
            None,
        ));
    }
    check_elements(&doc, root)?;
    let mut lines = Lines::new();
    let mut cut: Vec<std::ops::Range<usize>> = Vec::new();
    for node in root.descendants().filter(|n| n.is_element()) {
        let tag = node.tag_name().name();
        if matches!(tag, "link" | "joint") && node.parent() == Some(root) {
            if let Some(name) = node.attribute("name") {
                lines.insert(
                    format!("{tag} {name:?}"),
                    doc.text_pos_at(node.range().start).row,
                );
            }
        }
        let drop = matches!(tag, "visual" | "collision" | "gazebo" | "transmission")
            || (tag == "material" && node.parent() == Some(root));
        if drop && !cut.last().is_some_and(|r| r.contains(&node.range().start)) {
            cut.push(node.range());
        }
    }
    let mut out = String::with_capacity(xml.len());
    let mut at = 0;
    for r in cut {
        out.push_str(&xml[at..r.start]);
        at = r.end;
    }
    out.push_str(&xml[at..]);
    Ok((out, lines))
}

/// Structure checks urdf-rs would report without naming the element: every `link` and
/// `joint` has a name; a joint has a type, `<parent link>` and `<child link>`; `origin`
/// and `axis` vectors hold three numbers and a `mass` one.
fn check_elements(doc: &roxmltree::Document<'_>, root: roxmltree::Node<'_, '_>) -> Result<()> {
    for node in root.children().filter(|n| n.is_element()) {
        let tag = node.tag_name().name();
        if !matches!(tag, "link" | "joint") {
            continue;
        }
        let line = doc.text_pos_at(node.range().start).row;
        let name = node.attribute("name");
        let element = || match name {
            Some(n) => format!("{tag} {n:?} (line {line})"),
            None => format!("{tag} (line {line})"),
        };
        let fail = |message: String| Err(urdf_err(message, Some(element())));
        if name.is_none() {
            return fail(format!("<{tag}> has no name"));
        }
        if tag == "joint" {
            if node.attribute("type").is_none() {
                return fail("<joint> has no type".into());
            }
            for role in ["parent", "child"] {
                let has = node
                    .children()
                    .any(|c| c.has_tag_name(role) && c.attribute("link").is_some());
                if !has {
                    return fail(format!("<joint> has no <{role} link=\"…\"/>"));
                }
            }
        }
        for sub in node.descendants().filter(|n| n.is_element()) {
            let checks: &[(&str, usize)] = match sub.tag_name().name() {
                "origin" => &[("xyz", 3), ("rpy", 3)],
                "axis" => &[("xyz", 3)],
                "mass" => &[("value", 1)],
                _ => &[],
            };
            for &(attr, count) in checks {
                if let Some(text) = sub.attribute(attr) {
                    let numbers: Vec<&str> = text.split_whitespace().collect();
                    if numbers.len() != count || numbers.iter().any(|x| x.parse::<f64>().is_err()) {
                        let at = doc.text_pos_at(sub.range().start).row;
                        return fail(format!(
                            "<{} {attr}=\"{text}\"> (line {at}) needs {count} number(s)",
                            sub.tag_name().name()
                        ));
                    }
                }
            }
        }
    }
    Ok(())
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
            children[p].push(c);
        }
        Ok(Self {
            robot,
            link_index,
            parent_joint,
            children,
        })
    }

    fn parent_link(&self, link: usize) -> Option<usize> {
        self.parent_joint[link].map(|j| self.link_index[self.robot.joints[j].parent.link.as_str()])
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

    /// Pose of every link relative to the root with all joints at 0, visiting links
    /// from the root (fails on cycles or a forest).
    fn rest_poses(&self, root: usize) -> Result<Vec<SE3<f64>>> {
        let mut poses: Vec<Option<SE3<f64>>> = vec![None; self.robot.links.len()];
        poses[root] = Some(SE3::identity());
        let mut stack = vec![root];
        while let Some(l) = stack.pop() {
            for &c in &self.children[l] {
                let joint = &self.robot.joints[self.parent_joint[c].expect("child has a joint")];
                poses[c] = Some(poses[l].expect("visited").compose(&pose(&joint.origin)));
                stack.push(c);
            }
        }
        poses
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
            .collect()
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

fn build(robot: &urdf_rs::Robot, options: &UrdfOptions) -> Result<Model<f64>> {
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
    let t0 = tree.rest_poses(root)?;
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
        l = tree.parent_link(l).expect("a joint has a parent link");
    }
    path.reverse();
    // chain joints: movable joints on the path; `chain_link[k]` is the link carried by joint k
    let mut chain_link = vec![base];
    let mut b = ChainBuilder::new()
        .name(&robot.name)
        .base_name(&robot.links[base].name)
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
        let (lower, upper) = match joint.joint_type {
            urdf_rs::JointType::Continuous => (f64::NEG_INFINITY, f64::INFINITY),
            _ => (lim.lower, lim.upper),
        };
        b = b
            .joint(&joint.name, kind, placement, axis)
            .limits(JointLimits {
                lower,
                upper,
                velocity: lim.velocity,
                effort: lim.effort,
            });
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
    for (li, link) in robot.links.iter().enumerate() {
        let mut up = Some(li);
        let mut carrier = 0;
        while let Some(u) = up {
            if let Some(&k) = chain_index.get(&u) {
                carrier = k;
                break;
            }
            up = tree.parent_link(u);
        }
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
