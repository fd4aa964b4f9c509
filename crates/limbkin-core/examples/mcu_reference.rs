//! The host reference for the firmware in `examples/mcu`: runs the same computation
//! (`examples/mcu/src/arm.rs`) in f64 with heap storage and compares it with what the
//! firmware printed under QEMU (f32, fixed capacity, no allocator).
//!
//! ```text
//! cargo run -p limbkin-core --example mcu_reference -- examples/mcu/target/qemu-output.txt
//! ```
//! Tolerance (f32 against f64): every value within `F32_TOLERANCE · max(1, max |row|)` of
//! the f64 one, the row being the line's values (FK, J, torques, … have their own scales).
//! Without an argument it prints the f64 lines.

#[path = "../../../examples/mcu/src/arm.rs"]
#[allow(dead_code)]
mod arm;

use std::collections::BTreeMap;

/// f32 has a 6e-8 relative unit roundoff; the recursions over six joints and the
/// iterative solvers (SVD, IK) lose about two more digits.
const F32_TOLERANCE: f64 = 2e-5;

fn parse(text: &str) -> BTreeMap<String, Vec<f64>> {
    text.lines()
        .filter_map(|l| {
            let (name, values) = l.split_once(':')?;
            let v: Result<Vec<f64>, _> = values.split_whitespace().map(str::parse).collect();
            Some((name.trim().to_string(), v.ok()?))
        })
        .collect()
}

fn main() {
    let mut reference = String::new();
    arm::run::<f64, limbkin_core::Heap>(&mut reference).expect("the f64 reference runs");
    let Some(path) = std::env::args().nth(1) else {
        print!("{reference}");
        return;
    };
    let firmware = match std::fs::read_to_string(&path) {
        Ok(text) => text,
        Err(e) => {
            eprintln!("cannot read {path}: {e}");
            std::process::exit(2);
        }
    };
    let (want, got) = (parse(&reference), parse(&firmware));
    let mut failures = 0;
    for (name, w) in &want {
        let Some(g) = got.get(name) else {
            println!("MISSING {name}");
            failures += 1;
            continue;
        };
        let scale = w.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        let worst = w
            .iter()
            .zip(g)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        let ok = g.len() == w.len() && worst <= F32_TOLERANCE * scale;
        println!(
            "{} {name}: {} values, max |f32 − f64| = {worst:.2e} (scale {scale:.3e}, tolerance {:.1e})",
            if ok { "ok  " } else { "FAIL" },
            w.len(),
            F32_TOLERANCE * scale
        );
        failures += usize::from(!ok);
    }
    if failures > 0 {
        println!("{failures} lines differ");
        std::process::exit(1);
    }
    println!("the firmware's f32 results match the f64 host build");
}
