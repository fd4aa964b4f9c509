//! Workspace sizes in bytes for 6 and 7 joints, heap and fixed storage, f32 and f64
//! (for BENCHMARKS.md): `cargo run --release -p limbkin-benches --bin sizes`.

use limbkin_benches::{panda, ur5};
use limbkin_core::workspace::workspace_bytes;
use limbkin_core::{Fixed, Model, Storage};

fn row<S: Storage>(label: &str, m: &Model<f64, S>) {
    let m32: Model<f32, S> = m.cast();
    println!(
        "| {label} | {} | {} | {} | {} B | {} B |",
        m.dof(),
        m.frames().len(),
        core::any::type_name::<S>()
            .rsplit("::")
            .next()
            .unwrap_or(""),
        workspace_bytes(m),
        workspace_bytes(&m32)
    );
}

fn main() {
    println!("| model | joints | frames | storage | workspace f64 | workspace f32 |");
    println!("|---|---|---|---|---|---|");
    let (u, p) = (ur5(), panda());
    row("UR5 (URDF)", &u);
    row("UR5 (URDF)", &u.to_storage::<Fixed<6, 16>>().expect("fits"));
    row("Panda (URDF)", &p);
    row(
        "Panda (URDF)",
        &p.to_storage::<Fixed<7, 16>>().expect("fits"),
    );
}
