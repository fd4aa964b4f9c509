//! IK success rate and time per solve on UR5 and the Panda arm (issue 7's protocol), and
//! the same under TRAC-IK's published protocol, for BENCHMARKS.md:
//! ```text
//! cargo run --release -p limbkin-benches --bin ik_report [targets] [arm]
//! ```
//! Protocol 1: `targets` (default 10,000) reachable poses = FK of random configurations
//! within the limits, random starts within the limits, tolerance 1e-9 m and 1e-9 rad,
//! a 5 ms budget per target (restarts from new random starts until solved or out of time).
//! Protocol 2 (TRAC-IK, Beeson & Ames 2015): the same targets, every solve starting midway
//! between the limits, tolerance 1e-5, the same 5 ms budget.

use limbkin_benches::{ik_targets, models};
use limbkin_core::control::ik::{IkConfig, IkSolver};
use limbkin_core::rng::SplitMix64;
use std::time::{Duration, Instant};

const BUDGET: Duration = Duration::from_millis(5);

struct Stats {
    solved: usize,
    micros: Vec<f64>,
    restarts: usize,
    iterations: Vec<usize>,
}

/// `IkConfig::default()` (at most 50 restarts, no time budget), as Python's `Robot.ik`.
fn run_default(model: &limbkin_core::Model<f64>, targets: usize) -> Stats {
    let cases = ik_targets(model, targets, 42);
    let mut ik = IkSolver::new(model, IkConfig::default());
    let mut out = vec![0.0; model.dof()];
    let mut stats = Stats {
        solved: 0,
        micros: Vec::with_capacity(targets),
        restarts: 0,
        iterations: Vec::with_capacity(targets),
    };
    for (target, start) in &cases {
        let t0 = Instant::now();
        let r = ik
            .solve(model, target, model.tip(), start, &mut out)
            .expect("valid input");
        stats.micros.push(t0.elapsed().as_secs_f64() * 1e6);
        stats.solved += usize::from(r.converged);
        stats.restarts += r.restarts;
        stats.iterations.push(r.iterations);
    }
    stats
}

fn run(model: &limbkin_core::Model<f64>, tol: f64, midway: bool, targets: usize) -> Stats {
    let n = model.dof();
    let cases = ik_targets(model, targets, 42);
    // attempts of 100 iterations, no internal restarts: the budget loop restarts
    let config = IkConfig {
        tol_position: tol,
        tol_orientation: tol,
        restarts: 0,
        ..IkConfig::default()
    };
    let mut ik = IkSolver::new(model, config);
    let mut rng = SplitMix64::new(7);
    let mut out = vec![0.0; n];
    let mid: Vec<f64> = model
        .joints()
        .iter()
        .map(|j| {
            let (lo, hi) = limbkin_core::rng::joint_range(j);
            0.5 * (lo + hi)
        })
        .collect();
    let mut stats = Stats {
        solved: 0,
        micros: Vec::with_capacity(targets),
        restarts: 0,
        iterations: Vec::with_capacity(targets),
    };
    let mut start = vec![0.0; n];
    for (target, random_start) in &cases {
        start.copy_from_slice(if midway { &mid } else { random_start });
        let t0 = Instant::now();
        let mut attempts = 0;
        let mut iterations = 0;
        let solved = loop {
            let r = ik
                .solve(model, target, model.tip(), &start, &mut out)
                .expect("valid input");
            iterations += r.iterations;
            if r.converged {
                break true;
            }
            if t0.elapsed() > BUDGET {
                break false;
            }
            attempts += 1;
            for (k, j) in model.joints().iter().enumerate() {
                start[k] = rng.joint_position(j);
            }
        };
        stats.micros.push(t0.elapsed().as_secs_f64() * 1e6);
        stats.solved += usize::from(solved);
        stats.restarts += attempts;
        stats.iterations.push(iterations);
    }
    stats
}

fn report(name: &str, protocol: &str, s: &mut Stats) {
    let n = s.micros.len();
    s.micros.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let q = |p: f64| s.micros[((n as f64 * p) as usize).min(n - 1)];
    let mean = s.micros.iter().sum::<f64>() / n as f64;
    s.iterations.sort_unstable();
    let iterations = s.iterations.iter().sum::<usize>() as f64 / n as f64;
    println!(
        "| {name} | {protocol} | {:.2} % | {mean:.1} | {:.1} | {:.1} | {:.1} | {:.3} | {iterations:.1} | {} |",
        100.0 * s.solved as f64 / n as f64,
        q(0.5),
        q(0.95),
        q(0.99),
        s.restarts as f64 / n as f64,
        s.iterations[n / 2]
    );
}

fn main() {
    let targets: usize = std::env::args()
        .nth(1)
        .map_or(10_000, |a| a.parse().expect("a count"));
    // one arm only (`ur5`, `panda`, `dh7`), e.g. under callgrind
    let only = std::env::args().nth(2);
    println!("{targets} targets per arm, 5 ms budget per target");
    println!(
        "| arm | protocol | success | mean µs | median µs | p95 µs | p99 µs | mean restarts | mean iterations | median iterations |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for (name, model) in models() {
        if only.as_deref().is_some_and(|o| o != name) {
            continue;
        }
        let mut a = run(&model, 1e-9, false, targets);
        report(name, "random start, 1e-9", &mut a);
        let mut b = run(&model, 1e-5, true, targets);
        report(name, "TRAC-IK: midway start, 1e-5", &mut b);
        let mut c = run_default(&model, targets);
        report(name, "defaults (≤ 50 restarts, no budget), 1e-9", &mut c);
    }
}
