//! Optimize a g2o pose graph (VERTEX_SE2/EDGE_SE2, VERTEX_SE3:QUAT/EDGE_SE3:QUAT)
//! and print the initial and final cost Σ eᵀΩe with the time breakdown.
//!
//! `cargo run --release -p liekit-solve --example pgo_g2o -- FILE.g2o [lm|gn|dogleg] [OUT]`
//!
//! A tiny local reader for measurements only (the project's reader is
//! `liekit.solve.read_g2o`): vertex 0 (or the FIX'ed ones) is held fixed;
//! OUT, when given, receives one line per vertex with its parameters.
//! `PGO_EVAL=POSES` scores poses (one `x y θ` or `x y z qx qy qz qw` line per
//! vertex, e.g. GTSAM's result) with liekit's cost instead of solving.
//!
//! Measured (release build, 2 shared cores, load ≈ 2–3; final cost Σ eᵀΩe,
//! GTSAM 4.3.0's LM result scored with this cost):
//!
//! | graph | liekit lm | liekit gn | liekit dogleg | GTSAM lm |
//! |---|---|---|---|---|
//! | intel | 9.97e3 (100 it, not converged) | 215.8381211483 (6 it) | 215.8381211484 (20 it) | 6.700e6 (gives up at it 0; GN and dogleg raise IndeterminantLinearSystem) |
//! | parking-garage | 1.268384799265 (9 it) | 1.268384799265 | 1.268384799265 | 1.268384799265 |
//! | sphere2500 | 1351.401925852 (7 it) | 1351.401925852 | 1351.401925852 | 1351.401925852 |

use std::collections::HashMap;
use std::io::Write;
use std::time::Instant;

use liekit::lie::Array;
use liekit::{LieGroup, Se2, Se3};
use liekit_solve::{cost, solve, Method, Options, Problem, Robust};

fn upper_to_full(v: &[f64], d: usize) -> Vec<f64> {
    let mut m = vec![0.0; d * d];
    let mut k = 0;
    for r in 0..d {
        for c in r..d {
            m[r * d + c] = v[k];
            m[c * d + r] = v[k];
            k += 1;
        }
    }
    m
}

fn run<G: LieGroup<Scalar = f64> + Send + Sync>(
    text: &str,
    vtag: &str,
    etag: &str,
    parse: fn(&[f64]) -> G,
    method: Method,
    out: Option<&str>,
    t0: Instant,
) where
    G::Jacobian: Send + Sync,
    G::Tangent: Send + Sync,
{
    let d = G::DOF;
    let np = if d == 3 { 3 } else { 7 };
    let mut ids: HashMap<i64, usize> = HashMap::new();
    let mut x0 = Vec::new();
    let mut edges = Vec::new();
    let mut z = Vec::new();
    let mut info = Vec::new();
    let mut fixed_ids = Vec::new();
    for line in text.lines() {
        let mut it = line.split_whitespace();
        let Some(tag) = it.next() else { continue };
        let nums: Vec<f64> = it.map(|s| s.parse().unwrap()).collect();
        if tag == vtag {
            ids.insert(nums[0] as i64, x0.len());
            x0.push(parse(&nums[1..1 + np]));
        } else if tag == etag {
            edges.push((ids[&(nums[0] as i64)], ids[&(nums[1] as i64)]));
            z.push(parse(&nums[2..2 + np]));
            info.push(G::Jacobian::copy_from(&upper_to_full(&nums[2 + np..], d)));
        } else if tag == "FIX" {
            fixed_ids.extend(nums.iter().map(|v| *v as i64));
        }
    }
    let mut fixed = vec![false; x0.len()];
    if fixed_ids.is_empty() {
        fixed[0] = true;
    }
    for f in fixed_ids {
        fixed[ids[&f]] = true;
    }
    let p = Problem {
        x0,
        fixed,
        edges,
        z,
        info,
        prior_index: vec![],
        prior_z: vec![],
        prior_info: vec![],
    };
    let t_load = t0.elapsed().as_secs_f64();
    if let Some(path) = std::env::var_os("PGO_EVAL") {
        // evaluate the cost of poses given one per line in the file's vertex order
        let txt = std::fs::read_to_string(path).unwrap();
        let xs: Vec<G> = txt
            .lines()
            .map(|l| {
                parse(
                    &l.split_whitespace()
                        .map(|v| v.parse().unwrap())
                        .collect::<Vec<f64>>(),
                )
            })
            .collect();
        println!("eval cost {:.12e}", cost(&p, &xs, Robust::None));
        return;
    }
    let opt = Options {
        method,
        max_iterations: 100,
        rel_tol: 1e-10,
        abs_tol: 1e-12,
        verbose: true,
        ..Default::default()
    };
    let ts = Instant::now();
    let sol = solve(&p, &opt).unwrap();
    let t_solve = ts.elapsed().as_secs_f64();
    let h = &sol.history;
    let lt: f64 = h.linearize_time.iter().sum();
    let ft: f64 = h.factorize_time.iter().sum();
    println!(
        "vertices {} edges {} | initial cost {:.12e} final cost {:.12e} | iterations {} converged {}",
        p.x0.len(),
        p.edges.len(),
        h.cost[0],
        h.cost.last().unwrap(),
        h.iteration.len() - 1,
        sol.converged
    );
    println!(
        "load {:.4}s solve {:.4}s (linearize {:.4}s, factorize+solve {:.4}s, rest incl. cost evaluations {:.4}s) total {:.4}s",
        t_load,
        t_solve,
        lt,
        ft,
        t_solve - lt - ft,
        t0.elapsed().as_secs_f64()
    );
    println!("check cost {:.12e}", cost(&p, &sol.x, Robust::None));
    if let Some(path) = out {
        let mut f = std::fs::File::create(path).unwrap();
        for xk in &sol.x {
            let v: Vec<String> = xk
                .params()
                .as_ref()
                .iter()
                .map(|v| format!("{v:.17e}"))
                .collect();
            writeln!(f, "{}", v.join(" ")).unwrap();
        }
    }
}

fn se2(v: &[f64]) -> Se2<f64> {
    Se2::from_params(&[v[2].cos(), v[2].sin(), v[0], v[1]]).unwrap()
}

fn se3(v: &[f64]) -> Se3<f64> {
    Se3::from_params(&[v[3], v[4], v[5], v[6], v[0], v[1], v[2]]).unwrap()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let t0 = Instant::now();
    let text = std::fs::read_to_string(&args[1]).unwrap();
    let method = Method::parse(args.get(2).map(|s| s.as_str()).unwrap_or("lm")).unwrap();
    let out = args.get(3).map(|s| s.as_str());
    if text.contains("VERTEX_SE2") {
        run::<Se2<f64>>(&text, "VERTEX_SE2", "EDGE_SE2", se2, method, out, t0);
    } else {
        run::<Se3<f64>>(
            &text,
            "VERTEX_SE3:QUAT",
            "EDGE_SE3:QUAT",
            se3,
            method,
            out,
            t0,
        );
    }
}
