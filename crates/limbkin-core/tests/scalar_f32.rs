//! The algorithms are generic over the scalar: f32 agrees with f64.

use crate::common::{test_models, Rng};
use limbkin_core::algo::jacobian::frame_jacobian;
use limbkin_core::algo::kinematics::frame_placement;
use limbkin_core::{Reference, Workspace};

#[test]
fn f32_models_agree_with_f64() {
    for (name, model) in test_models() {
        let model32 = model.cast::<f32>();
        let (mut ws, mut ws32) = (Workspace::new(&model), Workspace::new(&model32));
        let mut rng = Rng::new(17);
        for _ in 0..50 {
            let q = rng.configuration(&model);
            let q32: Vec<f32> = q.iter().map(|&x| x as f32).collect();
            let p = frame_placement(&model, &mut ws, &q, model.tip()).unwrap();
            let p32 = frame_placement(&model32, &mut ws32, &q32, model32.tip()).unwrap();
            let err = (p.to_homogeneous() - p32.to_homogeneous().cast::<f64>()).amax();
            assert!(err < 1e-5, "{name}: f32 pose error {err}");
            let j = frame_jacobian(
                &model,
                &mut ws,
                &q,
                model.tip(),
                Reference::LocalWorldAligned,
            )
            .unwrap();
            let j32 = frame_jacobian(
                &model32,
                &mut ws32,
                &q32,
                model32.tip(),
                Reference::LocalWorldAligned,
            )
            .unwrap();
            assert!(
                (j - j32.clone().cast::<f64>()).amax() < 1e-5,
                "{name}: f32 Jacobian"
            );
        }
    }
}
