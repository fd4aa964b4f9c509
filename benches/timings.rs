//! limbkin's side of the Rust-vs-C++ comparison (`benches/cpp/compare.py`, `make bench-cpp`):
//!
//! ```text
//! cargo run --release -p limbkin-benches --bin timings -- URDF TIP [BASE] [--states N] [--check K] [--serve]
//! ```
//!
//! The protocol of `benches/cpp/timings.cpp`: the chain BASE (default: the URDF root) → TIP,
//! N (default 100,000) states q, q̇, q̈ with every entry in [−1, 1] generated ahead from
//! SplitMix64(seed 42), drawn state by state in the order q, q̇, q̈ — bit for bit the states
//! the C++ program times — then each algorithm once over all states, printing one line
//! `NAME MICROSECONDS` (mean per call). `--check K` prints every algorithm's output on the
//! first K states at full precision instead (`check K NAME x0 x1 …`, matrices column-major).
//! `--serve` reads commands `NAME K0 COUNT` from stdin and answers each with one line, the
//! mean microseconds per call of NAME over COUNT states from K0 (modulo N), after 16 untimed
//! calls: `compare.py` drives both programs in alternating bursts, so that both see the same
//! machine (a shared VM's speed drifts by 2× over tenths of a second).
//!
//! Two more names serve `benches/compare.py`'s batched FK + Jacobian: `fk_jacobian`, the
//! kernel of the Python module's fused batch (`kinematics_batch::frame_poses_and_jacobians`:
//! the tip poses row-major 4 × 4 and the LOCAL_WORLD_ALIGNED Jacobians row-major, into one
//! array each, four states at a time, as the module writes its outputs) on one thread, and
//! `fk_jacobian_all`, the same on every CPU (`std::thread::available_parallelism` threads,
//! each with its own workspace and its own share of the states and outputs; the time is from
//! the moment all threads are released together to the last one's end, per state): the
//! machine's limit for that batch.
//! And `minv_cholesky`: `M⁻¹` by CRBA and `L D Lᵀ`, which the Python module's `minv` runs
//! by default up to 8 joints (bench-cpp's `minv` is the ABA-based one, as Pinocchio's).

use std::hint::black_box;
use std::sync::Barrier;
use std::time::Instant;

use limbkin_core::algo::{
    aba, cholesky, coriolis, crba, dynamics_batch, jacobian, kinematics, kinematics_batch, rnea,
};
use limbkin_core::parse::urdf::UrdfOptions;
use limbkin_core::{Model, Reference, Workspace};

/// SplitMix64 → uniform in [−1, 1): bit-identical to `timings.cpp`.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

/// State `k` of a list of `n`-vectors stored one after the other.
fn st(x: &[f64], n: usize, k: usize) -> &[f64] {
    &x[k * n..(k + 1) * n]
}

fn die(msg: &str) -> ! {
    eprintln!("timings: {msg}");
    std::process::exit(2)
}

fn print_check<'a>(k: usize, name: &str, values: impl IntoIterator<Item = &'a f64>) {
    let mut line = format!("check {k} {name}");
    for v in values {
        // `{:?}` prints the shortest representation that reads back to the same f64
        line.push_str(&format!(" {v:?}"));
    }
    println!("{line}");
}

/// The mean time per call in µs of `run` over `count` states from `k0` (modulo `n_states`),
/// after 16 untimed calls.
fn time_burst(n_states: usize, k0: usize, count: usize, mut run: impl FnMut(usize)) -> f64 {
    for k in 0..16 {
        run((k0 + k) % n_states);
    }
    let t0 = Instant::now();
    for k in 0..count {
        run((k0 + k) % n_states);
    }
    t0.elapsed().as_secs_f64() * 1e6 / count as f64
}

/// µs per state of one call of a batch function on `count` states from `k0` (copied one
/// after the other, as a numpy batch holds them: `q`, `q̇`, `q̈`; `width` output numbers a
/// state), after one untimed call.
fn time_batch(
    (qs, vs, as_): (&[f64], &[f64], &[f64]),
    (n, width): (usize, usize),
    (k0, count): (usize, usize),
    mut run: impl FnMut(&[f64], &[f64], &[f64], &mut [f64]),
) -> f64 {
    let n_states = qs.len() / n;
    let copy = |x: &[f64]| -> Vec<f64> {
        (0..count)
            .flat_map(|k| st(x, n, (k0 + k) % n_states).iter().copied())
            .collect()
    };
    let (q, v, a) = (copy(qs), copy(vs), copy(as_));
    let mut out = vec![0.0; count * width];
    run(&q, &v, &a, &mut out);
    let t0 = Instant::now();
    run(black_box(&q), black_box(&v), black_box(&a), &mut out);
    let us = t0.elapsed().as_secs_f64() * 1e6 / count as f64;
    black_box(&out);
    us
}

/// µs per state of the Python module's fused `fk_jacobian` batch kernel
/// ([`kinematics_batch::frame_poses_and_jacobians`]: the tip pose row-major 4 × 4 and the
/// LOCAL_WORLD_ALIGNED Jacobian row-major, into one array each, as the module writes them)
/// over `count` states from `k0` on `threads` threads, each with its own workspace, its
/// share of the states (copied one after the other, as a numpy batch holds them) and its own
/// outputs, run once untimed: from the moment all threads leave a barrier to the last one's
/// end.
fn fk_jacobian_threads(
    model: &Model<f64>,
    qs: &[f64],
    (k0, count, threads): (usize, usize, usize),
) -> f64 {
    let n = model.dof();
    let n_states = qs.len() / n;
    let per = count.div_ceil(threads);
    let lwa = Reference::LocalWorldAligned;
    // one thread per share: fewer than `threads` when `count` is small
    let shares: Vec<(usize, usize)> = (0..count)
        .step_by(per)
        .map(|first| (first, per.min(count - first)))
        .collect();
    let barrier = Barrier::new(shares.len());
    let spans: Vec<(Instant, Instant)> = std::thread::scope(|scope| {
        let handles: Vec<_> = shares
            .iter()
            .map(|&(first, len)| {
                let barrier = &barrier;
                scope.spawn(move || {
                    let mut ws = Workspace::new(model);
                    let q: Vec<f64> = (0..len)
                        .flat_map(|k| st(qs, n, (k0 + first + k) % n_states).iter().copied())
                        .collect();
                    let (mut poses, mut jacobians) = (vec![0.0; 16 * len], vec![0.0; 6 * n * len]);
                    let mut run = |q: &[f64]| {
                        kinematics_batch::frame_poses_and_jacobians(
                            model,
                            &mut ws,
                            q,
                            model.tip(),
                            lwa,
                            &mut poses,
                            &mut jacobians,
                        )
                        .expect("fk_jacobian batch");
                    };
                    run(&q);
                    barrier.wait();
                    let t0 = Instant::now();
                    run(black_box(&q));
                    let t1 = Instant::now();
                    black_box((&poses, &jacobians));
                    (t0, t1)
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a timing thread"))
            .collect()
    });
    let start = spans.iter().map(|s| s.0).min().expect("a thread");
    let end = spans.iter().map(|s| s.1).max().expect("a thread");
    (end - start).as_secs_f64() * 1e6 / count as f64
}

fn main() {
    let mut pos: Vec<String> = Vec::new();
    let (mut n_states, mut n_check, mut serve) = (100_000usize, 0usize, false);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--states" | "--check" => {
                let v: usize = args
                    .next()
                    .and_then(|s| s.parse().ok())
                    .unwrap_or_else(|| die(&format!("{a} needs a number")));
                if a == "--states" {
                    n_states = v;
                } else {
                    n_check = v;
                }
            }
            "--serve" => serve = true,
            s if s.starts_with("--") => die(&format!("unknown option {s}")),
            _ => pos.push(a),
        }
    }
    if !(2..=3).contains(&pos.len()) {
        eprintln!("usage: timings URDF TIP [BASE] [--states N] [--check K] [--serve]");
        std::process::exit(2);
    }
    if n_states == 0 {
        die("--states must be positive");
    }
    let opts = UrdfOptions {
        base: pos.get(2).cloned(),
        tip: Some(pos[1].clone()),
        ..Default::default()
    };
    let model =
        Model::from_urdf_file(&pos[0], &opts).unwrap_or_else(|e| die(&format!("{}: {e}", pos[0])));
    let n = model.dof();
    let tip = model.tip();
    let mut ws = Workspace::new(&model);

    // the states, generated ahead (contiguous: state k is [k n, (k + 1) n))
    let mut rng = SplitMix64(42);
    let (mut qs, mut vs, mut as_) = (
        Vec::with_capacity(n_states * n),
        Vec::with_capacity(n_states * n),
        Vec::with_capacity(n_states * n),
    );
    for _ in 0..n_states {
        for x in [&mut qs, &mut vs, &mut as_] {
            for _ in 0..n {
                x.push(rng.next());
            }
        }
    }
    let lwa = Reference::LocalWorldAligned;
    let cpus = std::thread::available_parallelism().map_or(1, |c| c.get());

    if n_check > 0 {
        for k in 0..n_check.min(n_states) {
            let (q, v, a) = (st(&qs, n, k), st(&vs, n, k), st(&as_, n, k));
            let m = kinematics::frame_placement(&model, &mut ws, q, tip).expect("fk");
            let rp: Vec<f64> = m
                .rotation
                .iter()
                .chain(m.translation.iter())
                .copied()
                .collect();
            print_check(k, "fk", &rp);
            let j = jacobian::frame_jacobian(&model, &mut ws, q, tip, lwa).expect("jacobian");
            print_check(k, "jacobian", j.iter());
            let jd = jacobian::frame_jacobian_time_variation(&model, &mut ws, q, v, tip, lwa)
                .expect("jacobian_dot");
            print_check(k, "jacobian_dot", jd.iter());
            let tau = rnea::rnea(&model, &mut ws, q, v, a, &[]).expect("rnea");
            print_check(k, "rnea", tau.iter());
            let g = rnea::gravity_torques(&model, &mut ws, q).expect("gravity");
            print_check(k, "gravity", g.iter());
            let mm = crba::crba(&model, &mut ws, q).expect("crba");
            print_check(k, "crba", mm.iter());
            let qdd = aba::aba(&model, &mut ws, q, v, a, &[]).expect("aba");
            print_check(k, "aba", qdd.iter());
            let mi = aba::minv(&model, &mut ws, q).expect("minv");
            print_check(k, "minv", mi.iter());
            let c = coriolis::coriolis_matrix(&model, &mut ws, q, v).expect("coriolis");
            print_check(k, "coriolis", c.iter());
        }
        return;
    }

    // each algorithm by name, as in timings.cpp: the mean µs per call over `count` states
    // from `k0` (one loop instantiated per algorithm: no indirect call); None if unknown
    let mut dispatch = |name: &str, k0: usize, count: usize| -> Option<f64> {
        let (ws, model, ns) = (&mut ws, &model, n_states);
        let (qs, vs, as_) = (&qs, &vs, &as_);
        let q = |k| black_box(st(qs, n, k));
        let v = |k| black_box(st(vs, n, k));
        let a = |k| black_box(st(as_, n, k));
        Some(match name {
            "fk" => time_burst(ns, k0, count, |k| {
                black_box(kinematics::frame_placement(model, ws, q(k), tip).ok());
            }),
            "jacobian" => time_burst(ns, k0, count, |k| {
                black_box(jacobian::frame_jacobian(model, ws, q(k), tip, lwa).ok());
            }),
            "jacobian_dot" => time_burst(ns, k0, count, |k| {
                let jd = jacobian::frame_jacobian_time_variation(model, ws, q(k), v(k), tip, lwa);
                black_box(jd.ok());
            }),
            "rnea" => time_burst(ns, k0, count, |k| {
                black_box(rnea::rnea(model, ws, q(k), v(k), a(k), &[]).ok());
            }),
            "gravity" => time_burst(ns, k0, count, |k| {
                black_box(rnea::gravity_torques(model, ws, q(k)).ok());
            }),
            "crba" => time_burst(ns, k0, count, |k| {
                black_box(crba::crba(model, ws, q(k)).ok());
            }),
            // the third random vector serves as tau
            "aba" => time_burst(ns, k0, count, |k| {
                black_box(aba::aba(model, ws, q(k), v(k), a(k), &[]).ok());
            }),
            "minv" => time_burst(ns, k0, count, |k| {
                black_box(aba::minv(model, ws, q(k)).ok());
            }),
            // what Python's minv(method="auto") runs up to 8 joints (not in bench-cpp's table)
            "minv_cholesky" => time_burst(ns, k0, count, |k| {
                black_box(cholesky::minv_cholesky(model, ws, q(k)).ok());
            }),
            // the batch kernels of the Python module's rnea, nonlinear_effects and
            // gravity_torques batches, one thread (four states at a time)
            "rnea_batch" => time_batch((qs, vs, as_), (n, n), (k0, count), |q, v, a, out| {
                dynamics_batch::rnea_batch(model, ws, q, v, a, out).expect("rnea batch");
            }),
            "nonlinear_effects_batch" => {
                time_batch((qs, vs, as_), (n, n), (k0, count), |q, v, _, out| {
                    dynamics_batch::nonlinear_effects_batch(model, ws, q, v, out).expect("h batch");
                })
            }
            "crba_batch" => time_batch((qs, vs, as_), (n, n * n), (k0, count), |q, _, _, out| {
                dynamics_batch::mass_matrix_batch(model, ws, q, out).expect("M batch");
            }),
            "gravity_batch" => time_batch((qs, vs, as_), (n, n), (k0, count), |q, _, _, out| {
                dynamics_batch::gravity_torques_batch(model, ws, q, out).expect("g batch");
            }),
            "coriolis" => time_burst(ns, k0, count, |k| {
                black_box(coriolis::coriolis_matrix(model, ws, q(k), v(k)).ok());
            }),
            "fk_jacobian" => fk_jacobian_threads(model, qs, (k0, count, 1)),
            "fk_jacobian_all" => fk_jacobian_threads(model, qs, (k0, count, cpus)),
            _ => return None,
        })
    };

    if serve {
        use std::io::{BufRead, Write};
        let mut out = std::io::stdout().lock();
        for line in std::io::stdin().lock().lines() {
            let line = line.unwrap_or_else(|e| die(&format!("stdin: {e}")));
            let parts: Vec<&str> = line.split_whitespace().collect();
            let us = match parts.as_slice() {
                [name, k0, count] => match (k0.parse::<usize>(), count.parse::<usize>()) {
                    (Ok(k0), Ok(count)) if count > 0 => dispatch(name, k0, count),
                    _ => None,
                },
                _ => None,
            };
            let reply = match us {
                Some(us) => writeln!(out, "{us:.6}"),
                None => writeln!(out, "error {line}"),
            };
            if reply.and_then(|_| out.flush()).is_err() {
                return;
            }
        }
        return;
    }

    // each algorithm once over all states, after a warm-up of 1,000
    let names = [
        "fk",
        "jacobian",
        "jacobian_dot",
        "rnea",
        "gravity",
        "crba",
        "aba",
        "minv",
        "coriolis",
    ];
    for name in names {
        dispatch(name, 0, n_states.min(1000));
        let us = dispatch(name, 0, n_states).expect("a known algorithm");
        println!("{name} {us:.4}");
    }
}
