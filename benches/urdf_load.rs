//! URDF load time against document size (issue 9: linear-time loading):
//!
//! ```text
//! cargo run --release -p limbkin-benches --bin urdf_load [-- --max 20000]
//! ```
//!
//! Two families of generated documents, 10 to 20,000 links: a chain of one revolute joint
//! followed by links behind fixed joints (every link lumped into joint 1: the worst case
//! of the old quadratic loader), and a chain of revolute joints only. Each line: links,
//! bytes, the median of 5 loads in ms, and µs per link (flat = linear).

use limbkin_core::parse::urdf::UrdfOptions;
use limbkin_core::Model;
use std::time::Instant;

const INERTIAL: &str = r#"<inertial><mass value="0.5"/><origin xyz="0.1 0 0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>"#;

fn chain(links: usize, all_movable: bool) -> String {
    let mut s = String::from(r#"<robot name="long"><link name="l0"/>"#);
    for i in 1..=links {
        let kind = if i == 1 || all_movable {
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

fn main() {
    let max: usize = std::env::args()
        .skip_while(|a| a != "--max")
        .nth(1)
        .and_then(|v| v.parse().ok())
        .unwrap_or(20_000);
    println!("| document | links | bytes | load ms (median of 5) | µs per link |");
    println!("|---|---|---|---|---|");
    for (label, movable) in [
        ("1 revolute + fixed links", false),
        ("revolute joints only", true),
    ] {
        for links in [10, 100, 1_000, 5_000, 10_000, 20_000]
            .into_iter()
            .filter(|&n| n <= max)
        {
            let xml = chain(links, movable);
            let mut times: Vec<f64> = (0..5)
                .map(|_| {
                    let t = Instant::now();
                    let m = Model::from_urdf_str(&xml, &UrdfOptions::default()).expect("loads");
                    std::hint::black_box(m.dof());
                    t.elapsed().as_secs_f64() * 1e3
                })
                .collect();
            times.sort_by(f64::total_cmp);
            let ms = times[2];
            println!(
                "| {label} | {links} | {} | {ms:.2} | {:.1} |",
                xml.len(),
                ms * 1e3 / links as f64
            );
        }
    }
}
