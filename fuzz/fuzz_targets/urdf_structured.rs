//! `urdf_structured`: structure-aware URDF loading. The input (through `arbitrary`) either
//! takes one of the real URDFs (`tests/models/`, `fuzz/seeds/`) and applies up to eight
//! edits to it (a number replaced by NaN/inf/1e300/…, a line dropped or duplicated, a
//! name or link reference renamed to another one, a joint type changed), or describes a
//! robot — links and joints with random kinds, axes (zero, NaN, huge), origins, limits,
//! inertias (negative, NaN), missing elements, duplicate names, dangling references,
//! cycles — written out as URDF text. The text is loaded with a base and tip chosen by the
//! input; when it loads, every algorithm runs once on a fuzzed state
//! ([`limbkin_fuzz::exercise`]). Checks: no panic, no hang, and finite `Ok` outputs when
//! all the numbers involved are moderate.
#![no_main]

use arbitrary::{Arbitrary, Unstructured};
use libfuzzer_sys::fuzz_target;
use limbkin_core::{parse::urdf::UrdfOptions, Model};
use limbkin_fuzz::{all_moderate, exercise, moderate, Num, State};
use std::fmt::Write;

const SEEDS: [&str; 8] = [
    include_str!("../../tests/models/panda.urdf"),
    include_str!("../../tests/models/ur5.urdf"),
    include_str!("../seeds/double_pendulum.urdf"),
    include_str!("../seeds/panda.urdf"),
    include_str!("../seeds/so100.urdf"),
    include_str!("../seeds/ur5_robot.urdf"),
    include_str!("../seeds/xarm7.urdf"),
    include_str!("../seeds/z1.urdf"),
];

#[derive(Arbitrary, Debug)]
struct Input {
    source: Source,
    /// Base and tip: an index into the document's names (`None`: the default).
    base: Option<u8>,
    tip: Option<u8>,
    strict: bool,
    state: State,
}

#[derive(Arbitrary, Debug)]
enum Source {
    Seed { which: u8, edits: Vec<Edit> },
    Generated(Robot),
}

#[derive(Arbitrary, Debug)]
enum Edit {
    /// Replaces the `nth` number found in an attribute value.
    Number { nth: u16, value: Num },
    /// Deletes line `nth`.
    DropLine { nth: u16 },
    /// Copies line `from` before line `to` (duplicate names, a link with two parents, …).
    CopyLine { from: u16, to: u16 },
    /// Sets the `nth` `name="…"`/`link="…"` value to the `other`th one (cycles, dangling
    /// and duplicate names).
    Rename { nth: u16, other: u16 },
    /// Sets the `nth` `type="…"` value.
    JointType { nth: u16, kind: Kind },
}

/// Mostly the kinds a chain can have (revolute, continuous, prismatic, fixed), now and
/// then one it cannot (floating, planar, an unknown type).
#[derive(Debug, Clone, Copy)]
enum Kind {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
    Floating,
    Planar,
    Bogus,
}

impl<'a> Arbitrary<'a> for Kind {
    fn arbitrary(u: &mut Unstructured<'a>) -> arbitrary::Result<Self> {
        Ok(match u.arbitrary::<u8>()? % 16 {
            0..=5 => Kind::Revolute,
            6..=8 => Kind::Continuous,
            9..=10 => Kind::Prismatic,
            11..=12 => Kind::Fixed,
            13 => Kind::Floating,
            14 => Kind::Planar,
            _ => Kind::Bogus,
        })
    }
}

/// `Some` 15 times in 16 (and on a zero byte, what an exhausted input gives): for what a
/// valid URDF has (a joint's parent and child, limits).
#[derive(Debug)]
struct Usually<T>(Option<T>);

/// `Some` once in 16 (not on a zero byte): for what breaks a URDF (clashing names, an
/// extra joint).
#[derive(Debug)]
struct Rarely<T>(Option<T>);

impl<'a, T: Arbitrary<'a>> Arbitrary<'a> for Usually<T> {
    fn arbitrary(u: &mut Unstructured<'a>) -> arbitrary::Result<Self> {
        let some = u.arbitrary::<u8>()? % 16 != 5;
        Ok(Usually(if some { Some(u.arbitrary()?) } else { None }))
    }
}

impl<'a, T: Arbitrary<'a>> Arbitrary<'a> for Rarely<T> {
    fn arbitrary(u: &mut Unstructured<'a>) -> arbitrary::Result<Self> {
        let some = u.arbitrary::<u8>()? % 16 == 5;
        Ok(Rarely(if some { Some(u.arbitrary()?) } else { None }))
    }
}

impl Kind {
    fn as_str(self) -> &'static str {
        match self {
            Kind::Revolute => "revolute",
            Kind::Continuous => "continuous",
            Kind::Prismatic => "prismatic",
            Kind::Fixed => "fixed",
            Kind::Floating => "floating",
            Kind::Planar => "planar",
            Kind::Bogus => "bogus",
        }
    }
}

/// Mostly a chain: body `i` hangs from body `i - 1`, sometimes from another earlier link;
/// the `extra` joint connects any two links (a cycle, a link with two parents, …).
#[derive(Arbitrary, Debug)]
struct Robot {
    root: Link,
    bodies: Vec<(Link, Joint)>,
    extra: Rarely<(u8, u8, Joint)>,
}

#[derive(Arbitrary, Debug)]
struct Link {
    /// `None`: a unique name; `Some(k)`: `l{k % 4}`, which may repeat.
    name: Rarely<u8>,
    inertial: Option<Inertial>,
}

#[derive(Arbitrary, Debug)]
struct Inertial {
    origin: Option<Origin>,
    mass: Usually<Num>,
    inertia: Usually<[Num; 6]>,
}

#[derive(Arbitrary, Debug)]
struct Origin {
    xyz: Option<[Num; 3]>,
    rpy: Option<[Num; 3]>,
}

#[derive(Arbitrary, Debug)]
struct Joint {
    name: Rarely<u8>,
    kind: Kind,
    /// The parent link: below `0xc0` the previous one, else any earlier one; `None`: no
    /// `<parent>`.
    parent: Usually<u8>,
    has_child: Usually<()>,
    origin: Option<Origin>,
    axis: Option<[Num; 3]>,
    limit: Usually<[Usually<Num>; 4]>,
    dynamics: Option<[Usually<Num>; 2]>,
}

impl Robot {
    /// The URDF text, and whether every number in it is moderate.
    fn write(&self) -> (String, bool) {
        let mut w = Writer {
            xml: String::from("<robot name=\"fuzz\">\n"),
            moderate: true,
        };
        let link_name = |i: usize, l: &Link| match l.name.0 {
            Some(k) => format!("l{}", k % 4),
            None => format!("link{i}"),
        };
        w.link(&link_name(0, &self.root), &self.root);
        let bodies = self.bodies.iter().take(12).enumerate();
        for (i, (link, _)) in bodies.clone() {
            w.link(&link_name(i + 1, link), link);
        }
        let mut names = vec![link_name(0, &self.root)];
        names.extend(bodies.clone().map(|(i, (l, _))| link_name(i + 1, l)));
        for (i, (_, joint)) in bodies {
            let parent = joint.parent.0.map(|p| match p {
                0..0xc0 => names[i].as_str(),
                _ => names[usize::from(p) % (i + 1)].as_str(),
            });
            let child = joint.has_child.0.map(|()| names[i + 1].as_str());
            w.joint(i, joint, parent, child);
        }
        if let Some((p, c, joint)) = &self.extra.0 {
            let pick = |x: u8| names[usize::from(x) % names.len()].as_str();
            w.joint(100, joint, Some(pick(*p)), Some(pick(*c)));
        }
        w.xml.push_str("</robot>\n");
        (w.xml, w.moderate)
    }
}

struct Writer {
    xml: String,
    moderate: bool,
}

impl Writer {
    fn nums(&mut self, xs: &[Num]) -> String {
        self.moderate &= all_moderate(xs);
        xs.iter()
            .map(|x| format!("{:?}", x.0))
            .collect::<Vec<_>>()
            .join(" ")
    }

    fn origin(&mut self, o: &Option<Origin>) {
        let Some(o) = o else { return };
        self.xml.push_str("  <origin");
        if let Some(xyz) = &o.xyz {
            let s = self.nums(xyz);
            let _ = write!(self.xml, " xyz=\"{s}\"");
        }
        if let Some(rpy) = &o.rpy {
            let s = self.nums(rpy);
            let _ = write!(self.xml, " rpy=\"{s}\"");
        }
        self.xml.push_str("/>\n");
    }

    fn attrs(&mut self, names: &[&str], values: &[Usually<Num>]) -> String {
        let mut s = String::new();
        for (n, v) in names.iter().zip(values) {
            if let Some(v) = v.0 {
                let v = self.nums(&[v]);
                let _ = write!(s, " {n}=\"{v}\"");
            }
        }
        s
    }

    fn link(&mut self, name: &str, l: &Link) {
        let _ = writeln!(self.xml, "<link name=\"{name}\">");
        if let Some(i) = &l.inertial {
            self.xml.push_str(" <inertial>\n");
            self.origin(&i.origin);
            if let Some(m) = i.mass.0 {
                let m = self.nums(&[m]);
                let _ = writeln!(self.xml, "  <mass value=\"{m}\"/>");
            }
            if let Some(inertia) = &i.inertia.0 {
                let keys = ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"];
                let a = self.attrs(&keys, &inertia.map(|x| Usually(Some(x))));
                let _ = writeln!(self.xml, "  <inertia{a}/>");
            }
            self.xml.push_str(" </inertial>\n");
        }
        self.xml.push_str("</link>\n");
    }

    fn joint(&mut self, i: usize, j: &Joint, parent: Option<&str>, child: Option<&str>) {
        let name = match j.name.0 {
            Some(k) => format!("j{}", k % 4),
            None => format!("joint{i}"),
        };
        let _ = writeln!(
            self.xml,
            "<joint name=\"{name}\" type=\"{}\">",
            j.kind.as_str()
        );
        if let Some(p) = parent {
            let _ = writeln!(self.xml, " <parent link=\"{p}\"/>");
        }
        if let Some(c) = child {
            let _ = writeln!(self.xml, " <child link=\"{c}\"/>");
        }
        self.origin(&j.origin);
        if let Some(axis) = &j.axis {
            let s = self.nums(axis);
            let _ = writeln!(self.xml, " <axis xyz=\"{s}\"/>");
        }
        if let Some(l) = &j.limit.0 {
            let a = self.attrs(&["lower", "upper", "effort", "velocity"], l);
            let _ = writeln!(self.xml, " <limit{a}/>");
        }
        if let Some(d) = &j.dynamics {
            let a = self.attrs(&["damping", "friction"], d);
            let _ = writeln!(self.xml, " <dynamics{a}/>");
        }
        self.xml.push_str("</joint>\n");
    }
}

/// Byte ranges of the values of the attributes `keys` (`name="…"` → the `…`).
fn attribute_values(xml: &str, keys: &[&str]) -> Vec<std::ops::Range<usize>> {
    let mut out = Vec::new();
    for key in keys {
        let pat = format!(" {key}=\"");
        for (i, _) in xml.match_indices(&pat) {
            let start = i + pat.len();
            if let Some(len) = xml[start..].find('"') {
                out.push(start..start + len);
            }
        }
    }
    out
}

/// Byte ranges of the numbers inside attribute values.
fn numbers(xml: &str) -> Vec<std::ops::Range<usize>> {
    let keys = [
        "xyz", "rpy", "value", "ixx", "ixy", "ixz", "iyy", "iyz", "izz",
    ];
    let keys = keys.iter().chain(&[
        "lower", "upper", "effort", "velocity", "damping", "friction",
    ]);
    let mut out = Vec::new();
    for r in attribute_values(xml, &keys.copied().collect::<Vec<_>>()) {
        let mut at = r.start;
        for token in xml[r.clone()].split(' ') {
            if token.parse::<f64>().is_ok() {
                out.push(at..at + token.len());
            }
            at += token.len() + 1;
        }
    }
    out
}

fn replace(xml: &mut String, ranges: &[std::ops::Range<usize>], nth: u16, with: &str) {
    if !ranges.is_empty() {
        let r = ranges[usize::from(nth) % ranges.len()].clone();
        xml.replace_range(r, with);
    }
}

fn edit(xml: &mut String, e: &Edit) -> bool {
    let mut moderate_value = true;
    match e {
        Edit::Number { nth, value } => {
            moderate_value = moderate(value.0);
            replace(xml, &numbers(xml), *nth, &format!("{:?}", value.0));
        }
        Edit::DropLine { nth } | Edit::CopyLine { from: nth, .. } => {
            let mut lines: Vec<&str> = xml.lines().collect();
            let i = usize::from(*nth) % lines.len().max(1);
            if let Edit::CopyLine { to, .. } = e {
                let line = lines.get(i).copied().unwrap_or("");
                lines.insert(usize::from(*to) % (lines.len() + 1), line);
            } else if i < lines.len() {
                lines.remove(i);
            }
            *xml = lines.join("\n");
        }
        Edit::Rename { nth, other } => {
            let names = attribute_values(xml, &["name", "link"]);
            if !names.is_empty() {
                let other = xml[names[usize::from(*other) % names.len()].clone()].to_string();
                replace(xml, &names, *nth, &other);
            }
        }
        Edit::JointType { nth, kind } => {
            replace(xml, &attribute_values(xml, &["type"]), *nth, kind.as_str());
        }
    }
    moderate_value
}

fuzz_target!(|input: Input| {
    let (xml, numbers_moderate) = match &input.source {
        Source::Seed { which, edits } => {
            let mut xml = SEEDS[usize::from(*which) % SEEDS.len()].to_string();
            let mut moderate = true;
            for e in edits.iter().take(8) {
                moderate &= edit(&mut xml, e);
            }
            (xml, moderate)
        }
        Source::Generated(robot) => robot.write(),
    };
    let names = attribute_values(&xml, &["name"]);
    let pick = |i: Option<u8>| {
        let i = usize::from(i?);
        Some(match names.get(i % (names.len() + 1)) {
            Some(r) => xml[r.clone()].to_string(),
            None => String::from("no_such_link"),
        })
    };
    let options = UrdfOptions {
        base: pick(input.base),
        tip: pick(input.tip),
        strict: input.strict,
        ..UrdfOptions::default()
    };
    match Model::from_urdf_str(&xml, &options) {
        Ok(model) => exercise(&model, &input.state, numbers_moderate),
        Err(e) => drop(e.to_string()),
    }
});
