//! URDF loading on hostile and huge inputs: every limit of `UrdfLimits` named when hit,
//! time linear in the document, the gravity of a sub-chain, `<limit>`-less joints.

use limbkin_core::algo::rnea::gravity_torques;
use limbkin_core::parse::urdf::{UrdfLimits, UrdfOptions};
use limbkin_core::{DiagnosticKind, Error, Model, Workspace};
use std::time::Instant;

const INERTIAL: &str = r#"<inertial><mass value="0.5"/><origin xyz="0.1 0 0"/>
  <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>"#;

fn load(xml: &str, options: &UrdfOptions) -> limbkin_core::Result<Model<f64>> {
    Model::from_urdf_str(xml, options)
}

fn urdf_message(r: limbkin_core::Result<Model<f64>>) -> String {
    match r {
        Err(e @ Error::Urdf { .. }) => e.to_string(),
        Err(other) => panic!("expected a URDF error, got {other}"),
        Ok(m) => panic!("expected a URDF error, loaded {} joints", m.dof()),
    }
}

/// One revolute joint, then `fixed` links behind fixed joints and `movable` revolute ones.
fn long_chain(fixed: usize, movable: usize) -> String {
    let mut s = String::from(r#"<robot name="long"><link name="l0"/>"#);
    for i in 1..=fixed + movable {
        let kind = if i == 1 || i > fixed {
            "revolute"
        } else {
            "fixed"
        };
        s.push_str(&format!(
            r#"<link name="l{i}">{INERTIAL}</link><joint name="j{i}" type="{kind}"><parent link="l{}"/><child link="l{i}"/><origin xyz="0 0 0.01" rpy="0.1 0 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#,
            i - 1
        ));
    }
    s.push_str("</robot>");
    s
}

#[test]
fn a_document_nested_100000_deep_is_rejected_by_the_depth_limit() {
    // urdf-rs parses recursively: without the pre-pass limit this overflows the stack
    let n = 100_000;
    let xml = format!(
        r#"<robot name="d"><link name="a">{}{}</link></robot>"#,
        "<x>".repeat(n),
        "</x>".repeat(n)
    );
    let msg = urdf_message(load(&xml, &UrdfOptions::default()));
    assert!(msg.contains("max_depth = 64"), "{msg}");
    // raised, the limit lets a moderately deep (but meaningless) document through to the
    // URDF checks, and a real one loads
    let deep = format!(
        r#"<robot name="d"><link name="a"/><link name="b"/><joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint><x>{}{}</x></robot>"#,
        "<y>".repeat(80),
        "</y>".repeat(80)
    );
    assert!(urdf_message(load(&deep, &UrdfOptions::default())).contains("max_depth"));
    let limits = UrdfLimits {
        max_depth: 100,
        ..Default::default()
    };
    let options = UrdfOptions {
        limits,
        ..Default::default()
    };
    assert_eq!(
        load(&deep, &options)
            .expect("within the raised limit")
            .dof(),
        1
    );
}

#[test]
fn every_limit_is_named_when_hit() {
    let chain = long_chain(3, 2);
    let with = |limits: UrdfLimits| UrdfOptions {
        limits,
        ..Default::default()
    };
    let d = UrdfLimits::default;
    let cases = [
        (
            UrdfLimits {
                max_bytes: chain.len() - 1,
                ..d()
            },
            "more than max_bytes",
        ),
        (
            UrdfLimits {
                max_nodes: 20,
                ..d()
            },
            "more than max_nodes = 20",
        ),
        (
            UrdfLimits {
                max_depth: 3,
                ..d()
            },
            "deeper than max_depth = 3",
        ),
        (
            UrdfLimits {
                max_name_length: 2,
                ..d()
            },
            "more than max_name_length = 2",
        ),
        (
            UrdfLimits {
                max_attribute_length: 5,
                ..d()
            },
            "more than max_attribute_length = 5",
        ),
    ];
    for (limits, expected) in cases {
        let msg = urdf_message(load(&chain, &with(limits)));
        assert!(msg.contains(expected), "{expected}: {msg}");
        assert!(msg.contains("UrdfLimits"), "{msg}");
    }
    // exactly at each limit is fine
    let exact = UrdfLimits {
        max_bytes: chain.len(),
        max_name_length: 4,
        ..d()
    };
    assert_eq!(load(&chain, &with(exact)).expect("at the limits").dof(), 3);
}

#[test]
fn a_file_larger_than_max_bytes_is_refused_before_it_is_read() {
    let path = std::env::temp_dir().join(format!("limbkin-big-{}.urdf", std::process::id()));
    std::fs::write(&path, long_chain(50, 1)).expect("temp file");
    let options = UrdfOptions {
        limits: UrdfLimits {
            max_bytes: 1000,
            ..Default::default()
        },
        ..Default::default()
    };
    let msg = match Model::from_urdf_file(&path, &options) {
        Err(e) => e.to_string(),
        Ok(_) => panic!("loaded a file over max_bytes"),
    };
    std::fs::remove_file(&path).ok();
    assert!(msg.contains("more than max_bytes = 1000"), "{msg}");
}

/// Seconds to load `xml` (best of three: the machine is shared).
fn load_seconds(xml: &str) -> f64 {
    (0..3)
        .map(|_| {
            let t = Instant::now();
            load(xml, &UrdfOptions::default()).expect("loads");
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn loading_time_grows_linearly_with_the_number_of_links() {
    // 10,000 links behind fixed joints took 29 s when loading was quadratic (ancestor
    // walks, line numbers by scanning from the start, pairwise name checks); bounds here
    // are generous (shared machine): 8× the links must take well under the 64× of
    // quadratic growth, and 10,000 links well under a few seconds even in a debug build.
    let small = long_chain(1_250, 1);
    let large = long_chain(10_000, 1);
    let (ts, tl) = (load_seconds(&small), load_seconds(&large));
    assert!(
        tl / ts < 24.0,
        "8x the links took {:.1}x the time ({ts:.3} s, {tl:.3} s)",
        tl / ts
    );
    assert!(tl < 20.0, "10,000 links: {tl:.2} s");
    // many movable joints: joint names and frames checked in n log n
    let movable = long_chain(1, 4_000);
    let model = load(&movable, &UrdfOptions::default()).expect("4001 joints");
    assert_eq!(model.dof(), 4_001);
    assert_eq!(Workspace::new(&model).dof(), 4_001);
}

#[test]
fn a_revolute_or_prismatic_joint_without_limit_warns_and_is_an_error_when_strict() {
    let xml = r#"<robot name="t"><link name="a"/><link name="b"/><link name="c"/><link name="d"/>
      <joint name="free_hinge" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
      <joint name="free_slide" type="prismatic"><parent link="b"/><child link="c"/><axis xyz="1 0 0"/></joint>
      <joint name="wheel" type="continuous"><parent link="c"/><child link="d"/><axis xyz="0 1 0"/></joint>
    </robot>"#;
    let model = load(xml, &UrdfOptions::default()).expect("loads, with warnings");
    let warned: Vec<String> = model
        .diagnostics()
        .iter()
        .filter(|d| d.kind == DiagnosticKind::JointWithoutLimit)
        .map(|d| d.to_string())
        .collect();
    assert_eq!(warned.len(), 2, "{warned:?}"); // not the continuous joint
    assert!(
        warned[0].starts_with("joint \"free_hinge\": no <limit>"),
        "{warned:?}"
    );
    assert!(warned[1].starts_with("joint \"free_slide\""), "{warned:?}");
    // no limit of any kind (urdf-rs alone would read zero velocity and effort), the
    // continuous joint included
    for j in model.joints() {
        let l = &j.limits;
        assert!(
            l.lower == f64::NEG_INFINITY && l.upper == f64::INFINITY,
            "{:?}",
            j.name
        );
        assert!(
            l.velocity == f64::INFINITY && l.effort == f64::INFINITY,
            "{:?}",
            j.name
        );
    }
    let strict = UrdfOptions {
        strict: true,
        ..Default::default()
    };
    let msg = urdf_message(load(xml, &strict));
    assert!(
        msg.contains("free_hinge") && msg.contains("needs <limit>"),
        "{msg}"
    );
    assert!(msg.contains("line 2"), "{msg}");
}

#[test]
fn a_sub_chain_feels_the_root_gravity_in_its_base_frame() {
    // root → (fixed, turned 90° about x) → base → arm: the base's own −z is horizontal
    let xml = format!(
        r#"<robot name="t"><link name="world"/><link name="base"/><link name="arm">{INERTIAL}</link>
      <joint name="mount" type="fixed"><parent link="world"/><child link="base"/><origin rpy="1.5707963267948966 0 0"/></joint>
      <joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
        <limit lower="-3" upper="3" effort="1" velocity="1"/></joint></robot>"#
    );
    let sub = load(
        &xml,
        &UrdfOptions {
            base: Some("base".into()),
            ..Default::default()
        },
    )
    .expect("sub-chain");
    // R_x(90°)ᵀ (0, 0, −9.81) = (0, −9.81, 0)
    let g = sub.gravity();
    assert!(
        (g - nalgebra::Vector3::new(0.0, -9.81, 0.0)).norm() < 1e-12,
        "{g}"
    );
    // the same physics as the whole chain from the root: the arm's COM 0.1 m along x
    // (rotating about the base's z, horizontal in the world) at q = 0 feels 0.5·9.81·0.1
    let whole = load(&xml, &UrdfOptions::default()).expect("whole");
    for q in [0.0, 0.4, -1.2] {
        let mut ws = Workspace::new(&sub);
        let t_sub = gravity_torques(&sub, &mut ws, &[q]).expect("g")[0];
        let mut ws = Workspace::new(&whole);
        let t_whole = gravity_torques(&whole, &mut ws, &[q]).expect("g")[0];
        assert!((t_sub - t_whole).abs() < 1e-12, "{t_sub} vs {t_whole}");
        assert!(
            (t_sub - 0.5 * 9.81 * 0.1 * q.cos()).abs() < 1e-12,
            "{t_sub}"
        );
    }
}

#[test]
fn doubtful_inertias_of_links_the_chain_does_not_carry_do_not_warn() {
    // "antenna" hangs off the root, "tool" rides on the arm: only the tool's counts
    let bad = r#"<inertial><mass value="1"/><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/></inertial>"#;
    let xml = format!(
        r#"<robot name="t"><link name="root"/><link name="antenna">{bad}</link><link name="arm">{INERTIAL}</link><link name="tool">{bad}</link>
      <joint name="a" type="fixed"><parent link="root"/><child link="antenna"/></joint>
      <joint name="j" type="revolute"><parent link="root"/><child link="arm"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <joint name="t" type="fixed"><parent link="arm"/><child link="tool"/></joint></robot>"#
    );
    let model = load(
        &xml,
        &UrdfOptions {
            tip: Some("tool".into()),
            ..Default::default()
        },
    )
    .expect("loads");
    let names: Vec<&str> = model
        .diagnostics()
        .iter()
        .map(|d| d.link.as_str())
        .collect();
    assert_eq!(names, ["tool"]);
}
