//! Property tests: on random sparse nonlinear MCPs with random bounds
//! (infinite, one-sided, equal) and random starts (up to astronomically far
//! away) the solver never panics, and it reports `Solved` only when the
//! natural residual, recomputed here from a fresh evaluation of `F`, really
//! is within the tolerance.

mod solver_support;

use gne_core::mcp::{ClosureMcp, JacobianPattern, Mcp};
use gne_core::solver::{Reformulation, SolveStatus, Solver, SolverSettings};
use proptest::prelude::*;
use solver_support::{jacobian_fd_error, natural_residual_independent};

/// `F(z) = q + M z + c .* z^3 + s .* sin(z)`, with `M` sparse (pattern may
/// lack diagonal entries) and the nonlinear terms only on pattern diagonals.
#[derive(Debug, Clone)]
struct RandomProblem {
    n: usize,
    entries: Vec<(usize, usize, f64)>,
    q: Vec<f64>,
    cubic: Vec<f64>,
    wave: Vec<f64>,
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl RandomProblem {
    fn pattern(&self) -> JacobianPattern {
        let pairs: Vec<(usize, usize)> = self.entries.iter().map(|&(r, c, _)| (r, c)).collect();
        JacobianPattern::from_entries_merged(self.n, &pairs).unwrap()
    }

    fn residual(&self, z: &[f64], f: &mut [f64]) {
        f.copy_from_slice(&self.q);
        for &(r, c, v) in &self.entries {
            f[r] += v * z[c];
        }
        let pattern = self.pattern();
        for i in 0..self.n {
            if pattern.position(i, i).is_some() {
                f[i] += self.cubic[i] * z[i].powi(3) + self.wave[i] * z[i].sin();
            }
        }
    }

    fn into_mcp(self) -> impl Mcp {
        let pattern = self.pattern();
        let (me, me2) = (self.clone(), self.clone());
        let p = pattern.clone();
        ClosureMcp::new(
            self.lower.clone(),
            self.upper.clone(),
            pattern,
            move |z: &[f64], f: &mut [f64]| me.residual(z, f),
            move |z: &[f64], jac: &mut [f64]| {
                jac.fill(0.0);
                for &(r, c, v) in &me2.entries {
                    jac[p.position(r, c).unwrap()] += v;
                }
                for (i, &zi) in z.iter().enumerate() {
                    if let Some(k) = p.position(i, i) {
                        jac[k] += 3.0 * me2.cubic[i] * zi * zi + me2.wave[i] * zi.cos();
                    }
                }
            },
        )
        .unwrap()
    }
}

fn bounds() -> impl Strategy<Value = (f64, f64)> {
    let inf = f64::INFINITY;
    prop_oneof![
        Just((-inf, inf)),
        (-5.0..5.0f64).prop_map(move |a| (a, inf)),
        (-5.0..5.0f64).prop_map(move |b| (-inf, b)),
        (-5.0..5.0f64).prop_map(|a| (a, a)),
        (-5.0..5.0f64, 0.0..4.0f64).prop_map(|(a, w)| (a, a + w)),
    ]
}

fn start_value() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -10.0..10.0f64,
        1 => -1e6..1e6f64,
        1 => prop_oneof![Just(1e150), Just(-1e150), Just(1e300)],
        1 => Just(0.0),
    ]
}

fn random_problem() -> impl Strategy<Value = (RandomProblem, Vec<f64>)> {
    (1usize..7).prop_flat_map(|n| {
        (
            prop::collection::vec((0..n, 0..n, -3.0..3.0f64), 1..3 * n + 1),
            prop::collection::vec(-5.0..5.0f64, n),
            prop::collection::vec(prop_oneof![Just(0.0), 0.0..1.0f64], n),
            prop::collection::vec(prop_oneof![Just(0.0), -2.0..2.0f64], n),
            prop::collection::vec(bounds(), n),
            prop::collection::vec(start_value(), n),
        )
            .prop_map(move |(entries, q, cubic, wave, bounds, z0)| {
                let (lower, upper) = bounds.into_iter().unzip();
                (
                    RandomProblem {
                        n,
                        entries,
                        q,
                        cubic,
                        wave,
                        lower,
                        upper,
                    },
                    z0,
                )
            })
    })
}

fn settings() -> impl Strategy<Value = SolverSettings> {
    (
        prop::bool::ANY,
        prop_oneof![Just(1usize), Just(4usize)],
        1e-10..1e-6f64,
    )
        .prop_map(|(penalized, memory, tolerance)| SolverSettings {
            tolerance,
            nonmonotone_memory: memory,
            reformulation: if penalized {
                Reformulation::PenalizedFischerBurmeister { lambda: 0.9 }
            } else {
                Reformulation::FischerBurmeister
            },
            max_iterations: 60,
            ..Default::default()
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn never_panics_and_solved_means_solved((problem, z0) in random_problem(), settings in settings()) {
        let truth = problem.clone();
        let tolerance = settings.tolerance;
        let mut mcp = problem.into_mcp();
        let mut solver = Solver::new(mcp.pattern(), settings).unwrap();
        let report = solver.solve(&mut mcp, &z0).unwrap();
        prop_assert_eq!(report.z.len(), truth.n);
        if report.status == SolveStatus::Solved {
            let mut f = vec![0.0; truth.n];
            truth.residual(&report.z, &mut f);
            let r = natural_residual_independent(&truth.lower, &truth.upper, &report.z, &f);
            prop_assert!(r <= tolerance, "reported solved with residual {}", r);
            prop_assert_eq!(f, report.f);
        } else {
            prop_assert!(report.residual > tolerance || !report.residual.is_finite());
        }
    }

    #[test]
    fn random_jacobians_match_finite_differences((problem, _z0) in random_problem(), z in prop::collection::vec(-2.0..2.0f64, 6)) {
        let n = problem.n;
        let mut mcp = problem.into_mcp();
        prop_assert!(jacobian_fd_error(&mut mcp, &z[..n]) < 1e-6);
    }
}

#[test]
fn diagonally_dominant_random_problems_are_solved() {
    // With a strictly dominant positive diagonal and monotone nonlinear terms
    // (c >= 0, |s| small) F is a uniform P-function: a unique solution exists
    // and the solver must find it from any moderate start.
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    for case in 0..200 {
        let n = 1 + case % 6;
        let mut entries = Vec::new();
        for i in 0..n {
            let mut off = 0.0;
            for j in 0..n {
                if i != j && rng.random_bool(0.4) {
                    let v: f64 = rng.random_range(-1.0..1.0);
                    off += v.abs();
                    entries.push((i, j, v));
                }
            }
            entries.push((i, i, off + 0.5 + 0.5 + rng.random_range(0.0..1.0)));
        }
        let mut lower = vec![0.0; n];
        let mut upper = vec![0.0; n];
        for i in 0..n {
            let a: f64 = rng.random_range(-3.0..3.0);
            (lower[i], upper[i]) = match rng.random_range(0..5) {
                0 => (f64::NEG_INFINITY, f64::INFINITY),
                1 => (a, f64::INFINITY),
                2 => (f64::NEG_INFINITY, a),
                3 => (a, a),
                _ => (a, a + rng.random_range(0.0..3.0)),
            };
        }
        let problem = RandomProblem {
            n,
            entries,
            q: (0..n).map(|_| rng.random_range(-5.0..5.0)).collect(),
            cubic: (0..n).map(|_| rng.random_range(0.0..1.0)).collect(),
            wave: (0..n).map(|_| rng.random_range(-0.5..0.5)).collect(),
            lower,
            upper,
        };
        let z0: Vec<f64> = (0..n).map(|_| rng.random_range(-20.0..20.0)).collect();
        let truth = problem.clone();
        let mut mcp = problem.into_mcp();
        let mut solver = Solver::new(mcp.pattern(), SolverSettings::default()).unwrap();
        let report = solver.solve(&mut mcp, &z0).unwrap();
        assert!(
            report.is_solved(),
            "case {case}: {:?} {truth:?}",
            report.status
        );
        let mut f = vec![0.0; n];
        truth.residual(&report.z, &mut f);
        assert!(natural_residual_independent(&truth.lower, &truth.upper, &report.z, &f) <= 1e-8);
    }
}
