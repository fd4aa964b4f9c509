//! The pre-pass over a URDF document, before urdf-rs sees it: input limits, structure
//! checks with line numbers, and the kinematic part of the text.
//!
//! Everything here is linear in the document: one roxmltree parse (iterative, bounded by
//! [`UrdfLimits::max_nodes`]), one walk over its nodes, one index of line starts for
//! every line number (a binary search each, not a scan from the start). The limits are
//! checked before anything recursive runs: urdf-rs parses recursively and would overflow
//! the stack on a document nested 10⁵ deep.

use super::urdf_err;
use crate::error::Result;
use std::collections::{HashMap, HashSet};
use std::format;
use std::string::{String, ToString};
use std::vec::Vec;

/// Bounds on a URDF document, each checked before the document is interpreted; exceeding
/// one is an [`Error::Urdf`](crate::Error::Urdf) naming the limit. The defaults are far
/// above any real robot description (the largest in `example-robot-data` is ~2 MB, nested
/// 6 deep, with names under 60 bytes).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UrdfLimits {
    /// Largest document, in bytes (default 64 MiB). Checked before a file is read.
    pub max_bytes: usize,
    /// Deepest nesting of elements, `<robot>` being depth 1 (default 64).
    pub max_depth: usize,
    /// Most XML nodes: elements, text runs, comments, processing instructions (default
    /// 4,000,000).
    pub max_nodes: u32,
    /// Longest link, joint or frame name, in bytes (default 1024).
    pub max_name_length: usize,
    /// Longest attribute value of any other attribute, in bytes (default 16 KiB; mesh
    /// paths and number lists).
    pub max_attribute_length: usize,
}

impl Default for UrdfLimits {
    fn default() -> Self {
        Self {
            max_bytes: 64 << 20,
            max_depth: 64,
            max_nodes: 4_000_000,
            max_name_length: 1024,
            max_attribute_length: 16 << 10,
        }
    }
}

/// Line of each `link "name"` / `joint "name"` element, for error messages.
pub(super) type Lines = HashMap<String, u32>;

/// What the pre-pass hands on.
pub(super) struct Prepared {
    /// The document without the elements kinematics and dynamics never read.
    pub xml: String,
    /// Line of each link and joint element.
    pub lines: Lines,
    /// Joints without a `<limit>` element (urdf-rs would read zeros: no motion allowed,
    /// zero effort and velocity); the spec requires one for revolute and prismatic joints.
    pub joints_without_limit: HashSet<String>,
}

/// Byte offsets of line starts: the line of any offset by binary search.
struct LineIndex(Vec<usize>);

impl LineIndex {
    fn new(text: &str) -> Self {
        let starts = core::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        Self(starts)
    }

    /// 1-based line of byte offset `pos`.
    fn line(&self, pos: usize) -> u32 {
        self.0.partition_point(|&start| start <= pos) as u32
    }
}

/// Checks the limits and the XML (errors carry line numbers), records element lines and
/// limit-less joints, and removes the `visual`, `collision`, `material`, `gazebo` and
/// `transmission` elements: kinematics and dynamics never read them, and urdf-rs rejects
/// some vendor geometry (e.g. `<texture/>`).
pub(super) fn prepare(xml: &str, limits: &UrdfLimits) -> Result<Prepared> {
    if xml.len() > limits.max_bytes {
        return Err(limit_err(format!(
            "the document has {} bytes, more than max_bytes = {}",
            xml.len(),
            limits.max_bytes
        )));
    }
    let options = roxmltree::ParsingOptions {
        allow_dtd: false,
        nodes_limit: limits.max_nodes,
        ..Default::default()
    };
    let doc = roxmltree::Document::parse_with_options(xml, options).map_err(|e| match e {
        roxmltree::Error::NodesLimitReached => limit_err(format!(
            "the document has more than max_nodes = {} XML nodes",
            limits.max_nodes
        )),
        e => urdf_err(format!("malformed XML: {e}"), None),
    })?;
    let index = LineIndex::new(xml);
    let line_of = |node: roxmltree::Node<'_, '_>| index.line(node.range().start);
    check_limits(&doc, limits, &line_of)?;
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        return Err(urdf_err(
            format!(
                "the root element is <{}>, expected <robot> (line {})",
                root.tag_name().name(),
                line_of(root)
            ),
            None,
        ));
    }
    check_elements(root, &line_of)?;
    let mut lines = Lines::new();
    let mut joints_without_limit = HashSet::new();
    for node in root.children().filter(|n| n.is_element()) {
        let tag = node.tag_name().name();
        let Some(name) = node.attribute("name") else {
            continue;
        };
        if matches!(tag, "link" | "joint") {
            lines.insert(format!("{tag} {name:?}"), line_of(node));
        }
        if tag == "joint" && !node.children().any(|c| c.has_tag_name("limit")) {
            joints_without_limit.insert(name.to_string());
        }
    }
    let mut cut: Vec<core::ops::Range<usize>> = Vec::new();
    for node in root.descendants().filter(|n| n.is_element()) {
        let tag = node.tag_name().name();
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
    Ok(Prepared {
        xml: out,
        lines,
        joints_without_limit,
    })
}

fn limit_err(message: String) -> crate::Error {
    urdf_err(
        format!("{message} (a limit of UrdfLimits / from_urdf(limits=...))"),
        None,
    )
}

/// Nesting depth and attribute lengths, in one pass over the nodes.
fn check_limits(
    doc: &roxmltree::Document<'_>,
    limits: &UrdfLimits,
    line_of: &impl Fn(roxmltree::Node<'_, '_>) -> u32,
) -> Result<()> {
    // nodes come in document order, a parent before its children: depth[parent] + 1
    let mut depth = std::vec![0usize; doc.descendants().len()];
    for node in doc.descendants().filter(|n| n.is_element()) {
        let d = node.parent().map_or(0, |p| depth[p.id().get_usize()]) + 1;
        depth[node.id().get_usize()] = d;
        if d > limits.max_depth {
            return Err(limit_err(format!(
                "elements are nested deeper than max_depth = {} (line {})",
                limits.max_depth,
                line_of(node)
            )));
        }
        for a in node.attributes() {
            let (limit, what) = if a.name() == "name" || a.name() == "link" {
                (limits.max_name_length, "max_name_length")
            } else {
                (limits.max_attribute_length, "max_attribute_length")
            };
            if a.value().len() > limit {
                return Err(limit_err(format!(
                    "attribute {:?} of <{}> (line {}) has {} bytes, more than {what} = {limit}",
                    a.name(),
                    node.tag_name().name(),
                    line_of(node),
                    a.value().len()
                )));
            }
        }
    }
    Ok(())
}

/// Structure checks urdf-rs would report without naming the element: every `link` and
/// `joint` has a name; a joint has a type, `<parent link>` and `<child link>`; `origin`
/// and `axis` vectors hold three numbers and a `mass` one.
fn check_elements(
    root: roxmltree::Node<'_, '_>,
    line_of: &impl Fn(roxmltree::Node<'_, '_>) -> u32,
) -> Result<()> {
    for node in root.children().filter(|n| n.is_element()) {
        let tag = node.tag_name().name();
        if !matches!(tag, "link" | "joint") {
            continue;
        }
        let line = line_of(node);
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
                        return fail(format!(
                            "<{} {attr}=\"{text}\"> (line {}) needs {count} number(s)",
                            sub.tag_name().name(),
                            line_of(sub)
                        ));
                    }
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::LineIndex;

    #[test]
    fn line_index_gives_one_based_lines() {
        let index = LineIndex::new("a\nbc\n\nd");
        let lines: std::vec::Vec<u32> = (0..7).map(|p| index.line(p)).collect();
        assert_eq!(lines, [1, 1, 2, 2, 2, 3, 4]);
    }
}
