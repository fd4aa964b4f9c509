//! The firmware's computation (`examples/mcu/src/arm.rs`) on the host: f32 in fixed-capacity
//! storage against f64 on the heap, at the tolerance the QEMU comparison uses.

#[path = "../../../examples/mcu/src/arm.rs"]
#[allow(dead_code)]
mod arm;

fn values(text: &str) -> Vec<(String, Vec<f64>)> {
    text.lines()
        .map(|l| {
            let (name, v) = l.split_once(':').unwrap();
            (
                name.to_string(),
                v.split_whitespace().map(|x| x.parse().unwrap()).collect(),
            )
        })
        .collect()
}

#[test]
fn the_firmware_computation_in_f32_fixed_storage_matches_f64_heap() {
    let (mut wide, mut narrow) = (String::new(), String::new());
    arm::run::<f64, limbkin_core::Heap>(&mut wide).unwrap();
    arm::run::<f32, limbkin_core::Fixed<6, 10>>(&mut narrow).unwrap();
    let (w, n) = (values(&wide), values(&narrow));
    assert_eq!(w.len(), 10);
    for ((name, a), (_, b)) in w.iter().zip(&n) {
        let scale = a.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        for (x, y) in a.iter().zip(b) {
            assert!(
                (x - y).abs() <= 2e-5 * scale,
                "{name}: {x} vs {y} (scale {scale})"
            );
        }
    }
    // the same code in f64 fixed storage gives the heap's bits
    let mut fixed64 = String::new();
    arm::run::<f64, limbkin_core::Fixed<6, 10>>(&mut fixed64).unwrap();
    assert_eq!(fixed64, wide);
}
