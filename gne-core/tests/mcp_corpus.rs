//! A corpus of classic mixed / nonlinear complementarity test problems from
//! the literature (MCPLIB, the Hock-Schittkowski and Moré-Garbow-Hillstrom
//! collections, and the LCP literature), each with its published starting
//! point(s) and known solution(s), run through the default solver.
//!
//! What is checked, for every problem:
//! 1. the hand-coded Jacobian against central finite differences of `F`;
//! 2. the published solution(s) against the MCP, with this file's own `F`
//!    (published values with rounded digits are first refined by a plain
//!    Newton iteration on the equations of their free components, which may
//!    move them by no more than the published rounding);
//! 3. from every published start, the default solver either returns `Solved`
//!    at a point that matches a known solution (or lies in a known solution
//!    set), or returns some other status: `Solved` at a wrong point fails;
//! 4. the (problem, start) pairs the default solver solved when this corpus
//!    was written ([`EXPECTED_SOLVED`]) are still solved.
//!
//! `cargo test --release -p gne-core --test mcp_corpus -- --nocapture` prints
//! the markdown table kept in `docs/mcp-corpus.md`.
//!
//! Jacobians use the dense pattern: every problem here has `n <= 8`.
//! Problems already in `solver_nonlinear.rs` / `solver_lcp.rs` are hand-made
//! or random, so nothing here duplicates them.

use gne_core::mcp::{ClosureMcp, JacobianPattern, Mcp, natural_residual};
use gne_core::solver::{Method, SolveReport, SolveStatus, Solver, SolverSettings};

const INF: f64 = f64::INFINITY;

/// `F` (into the second argument) or the dense row-major Jacobian
/// (`jac[r * n + c] = dF_r / dz_c`) of a corpus problem.
type Eval = Box<dyn Fn(&[f64], &mut [f64])>;

/// A published starting point.
struct Start {
    /// Short label shown in the table, e.g. `"run3"` or `"e"`.
    label: &'static str,
    /// The point itself.
    z0: Vec<f64>,
}

/// A published solution point.
struct KnownPoint {
    /// The published values.
    z: Vec<f64>,
    /// How far the published values may be from an exact solution (their
    /// rounding). `0.0` marks a closed-form solution, checked as given;
    /// otherwise the point is refined by [`refine_on_free_components`] first,
    /// and may move by at most this much.
    rounding: f64,
}

/// What is known about a problem's solutions.
enum Known {
    /// Finitely many published solutions (all that are known).
    Points(Vec<KnownPoint>),
    /// A continuum: `distance(z)` is the distance of `z` from the solution
    /// set, and `members` are published members of the set (checked against
    /// the MCP and against `distance`).
    Set {
        /// Distance from the set (0 exactly on it).
        distance: fn(&[f64]) -> f64,
        /// Closed-form members of the set.
        members: Vec<Vec<f64>>,
    },
}

/// One corpus problem: bounds, `F`, its Jacobian, published starts and
/// solutions, and where they come from.
struct Problem {
    /// Name used in the table and in [`EXPECTED_SOLVED`].
    name: &'static str,
    /// Lower bounds (`-inf` where none).
    lower: Vec<f64>,
    /// Upper bounds (`+inf` where none).
    upper: Vec<f64>,
    /// `F(z)`.
    f: Eval,
    /// Dense row-major Jacobian of `F`.
    jac: Eval,
    /// Published starting points.
    starts: Vec<Start>,
    /// Published solution(s).
    known: Known,
    /// A solver result matches a known point if it is within
    /// `match_tol * max(1, |z*|_inf)` of it in the max norm (or within
    /// `match_tol` of the set). `1e-6` unless the solution is singular, where
    /// a natural residual of `1e-8` only bounds the distance by about its
    /// square root.
    match_tol: f64,
}

impl Problem {
    fn n(&self) -> usize {
        self.lower.len()
    }

    /// `F(z)` as a new vector.
    fn eval(&self, z: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.n()];
        (self.f)(z, &mut out);
        out
    }

    /// The dense row-major Jacobian at `z`.
    fn jacobian(&self, z: &[f64]) -> Vec<f64> {
        let n = self.n();
        let mut out = vec![0.0; n * n];
        (self.jac)(z, &mut out);
        out
    }

    /// Natural residual of `z` with this file's own `F`.
    fn residual(&self, z: &[f64]) -> f64 {
        natural_residual(&self.lower, &self.upper, z, &self.eval(z))
    }

    /// Runs the default solver from `z0` on a [`ClosureMcp`] wrapping this
    /// problem (dense pattern; CSC order is column-major).
    fn solve(&self, z0: &[f64], settings: &SolverSettings) -> SolveReport {
        let n = self.n();
        let mut dense = vec![0.0; n * n];
        let mut mcp = ClosureMcp::new(
            self.lower.clone(),
            self.upper.clone(),
            JacobianPattern::dense(n),
            |z: &[f64], out: &mut [f64]| (self.f)(z, out),
            move |z: &[f64], values: &mut [f64]| {
                (self.jac)(z, &mut dense);
                for c in 0..n {
                    for r in 0..n {
                        values[c * n + r] = dense[r * n + c];
                    }
                }
            },
        )
        .unwrap();
        let mut solver = Solver::new(mcp.pattern(), settings.clone()).unwrap();
        solver.solve(&mut mcp, z0).unwrap()
    }

    /// The exact solutions to compare solver results with: closed-form
    /// points as given, rounded ones refined (see [`KnownPoint::rounding`]).
    fn reference_points(&self) -> Vec<Vec<f64>> {
        match &self.known {
            Known::Points(points) => points
                .iter()
                .map(|p| {
                    if p.rounding == 0.0 {
                        p.z.clone()
                    } else {
                        refine_on_free_components(self, &p.z)
                    }
                })
                .collect(),
            Known::Set { members, .. } => members.clone(),
        }
    }

    /// Which known solution `z` matches (see [`Problem::match_tol`]): the
    /// index of the known point, `Some(0)` for a solution set, or `None`.
    fn matched_known(&self, z: &[f64]) -> Option<usize> {
        match &self.known {
            Known::Points(_) => self.reference_points().iter().position(|s| {
                let scale = s.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                max_diff(z, s) <= self.match_tol * scale
            }),
            Known::Set { distance, .. } => (distance(z) <= self.match_tol).then_some(0),
        }
    }
}

/// `|a - b|_inf`.
fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

/// Solves the dense `n x n` system `a x = b` (row-major `a`) by Gaussian
/// elimination with partial pivoting; `None` if a pivot vanishes.
fn dense_solve(mut a: Vec<f64>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    for k in 0..n {
        let p = (k..n).max_by(|&i, &j| a[i * n + k].abs().total_cmp(&a[j * n + k].abs()))?;
        if a[p * n + k].abs() < 1e-300 {
            return None;
        }
        if p != k {
            for c in 0..n {
                a.swap(k * n + c, p * n + c);
            }
            b.swap(k, p);
        }
        for i in k + 1..n {
            let m = a[i * n + k] / a[k * n + k];
            for c in k..n {
                a[i * n + c] -= m * a[k * n + c];
            }
            b[i] -= m * b[k];
        }
    }
    let mut x = vec![0.0; n];
    for k in (0..n).rev() {
        let s: f64 = (k + 1..n).map(|c| a[k * n + c] * x[c]).sum();
        x[k] = (b[k] - s) / a[k * n + k];
    }
    Some(x)
}

/// Refines a published solution given with rounded digits: the components
/// on a bound stay there, and plain Newton steps (no solver code involved)
/// solve `F_I(z) = 0` for the free components `I`.
fn refine_on_free_components(problem: &Problem, published: &[f64]) -> Vec<f64> {
    let n = problem.n();
    let free: Vec<usize> = (0..n)
        .filter(|&i| problem.lower[i] < published[i] && published[i] < problem.upper[i])
        .collect();
    let mut z = published.to_vec();
    for _ in 0..30 {
        let f = problem.eval(&z);
        if free
            .iter()
            .all(|&i| f[i].abs() <= 1e-14 * (1.0 + z[i].abs()))
        {
            break;
        }
        let jac = problem.jacobian(&z);
        let m = free.len();
        let mut a = vec![0.0; m * m];
        for (r, &i) in free.iter().enumerate() {
            for (c, &j) in free.iter().enumerate() {
                a[r * m + c] = jac[i * n + j];
            }
        }
        let rhs: Vec<f64> = free.iter().map(|&i| -f[i]).collect();
        let step = dense_solve(a, rhs).expect("singular Jacobian while refining a published point");
        for (k, &i) in free.iter().enumerate() {
            z[i] += step[k];
        }
    }
    z
}

// ------------------------------------------------------------------ problems

/// Kojima-Shindo NCP (MCPLIB `kojshin`): M. Kojima and S. Shindo,
/// "Extensions of Newton and quasi-Newton methods to systems of PC^1
/// equations", J. Oper. Res. Soc. Japan 29 (1986) 352-374. Two solutions:
/// the degenerate `(sqrt(6)/2, 0, 0, 1/2)` (z3 = 0 with F3 = 0) and the
/// non-degenerate `(1, 0, 3, 0)`. Starts: the eight `run1..run8` columns of
/// MCPLIB's `kojshin.gms` `initpt` table.
fn kojima_shindo() -> Problem {
    let f = |x: &[f64], f: &mut [f64]| {
        f[0] = 3.0 * x[0] * x[0] + 2.0 * x[0] * x[1] + 2.0 * x[1] * x[1] + x[2] + 3.0 * x[3] - 6.0;
        f[1] = 2.0 * x[0] * x[0] + x[0] + x[1] * x[1] + 10.0 * x[2] + 2.0 * x[3] - 2.0;
        f[2] = 3.0 * x[0] * x[0] + x[0] * x[1] + 2.0 * x[1] * x[1] + 2.0 * x[2] + 9.0 * x[3] - 9.0;
        f[3] = x[0] * x[0] + 3.0 * x[1] * x[1] + 2.0 * x[2] + 3.0 * x[3] - 3.0;
    };
    let jac = |x: &[f64], j: &mut [f64]| {
        j.copy_from_slice(&[
            6.0 * x[0] + 2.0 * x[1],
            2.0 * x[0] + 4.0 * x[1],
            1.0,
            3.0,
            4.0 * x[0] + 1.0,
            2.0 * x[1],
            10.0,
            2.0,
            6.0 * x[0] + x[1],
            x[0] + 4.0 * x[1],
            2.0,
            9.0,
            2.0 * x[0],
            6.0 * x[1],
            2.0,
            3.0,
        ]);
    };
    Problem {
        name: "kojshin",
        lower: vec![0.0; 4],
        upper: vec![INF; 4],
        f: Box::new(f),
        jac: Box::new(jac),
        starts: mcplib_josephy_kojshin_starts(),
        known: Known::Points(vec![
            KnownPoint {
                z: vec![6f64.sqrt() / 2.0, 0.0, 0.0, 0.5],
                rounding: 0.0,
            },
            KnownPoint {
                z: vec![1.0, 0.0, 3.0, 0.0],
                rounding: 0.0,
            },
        ]),
        match_tol: 1e-6,
    }
}

/// The eight starting points shared by MCPLIB's `josephy` and `kojshin`
/// (`initpt` / `xinit` table, columns 1-8).
fn mcplib_josephy_kojshin_starts() -> Vec<Start> {
    let table: [(&str, [f64; 4]); 8] = [
        ("run1", [0.0, 0.0, 0.0, 0.0]),
        ("run2", [1.0, 1.0, 1.0, 1.0]),
        ("run3", [100.0, 100.0, 100.0, 100.0]),
        ("run4", [1.0, 0.0, 1.0, 0.0]),
        ("run5", [1.0, 0.0, 0.0, 0.0]),
        ("run6", [0.0, 1.0, 1.0, 0.0]),
        ("run7", [0.0, 1.0, 0.0, 1.0]),
        ("run8", [1.25, 0.0, 0.0, 0.5]),
    ];
    table
        .iter()
        .map(|&(label, z)| Start {
            label,
            z0: z.to_vec(),
        })
        .collect()
}

/// Josephy's NCP (MCPLIB `josephy`, "complementarity problem from Kojima,
/// via Josephy"): N. H. Josephy, "Newton's method for generalized equations",
/// Tech. Report 1965, MRC, Univ. of Wisconsin (1979). The Kojima-Shindo map
/// with other coefficients in F2 and F3; solution `(sqrt(6)/2, 0, 0, 1/2)`,
/// non-degenerate. Starts: the eight columns of MCPLIB's `josephy` data.
fn josephy() -> Problem {
    let f = |x: &[f64], f: &mut [f64]| {
        f[0] = 3.0 * x[0] * x[0] + 2.0 * x[0] * x[1] + 2.0 * x[1] * x[1] + x[2] + 3.0 * x[3] - 6.0;
        f[1] = 2.0 * x[0] * x[0] + x[0] + x[1] * x[1] + 3.0 * x[2] + 2.0 * x[3] - 2.0;
        f[2] = 3.0 * x[0] * x[0] + x[0] * x[1] + 2.0 * x[1] * x[1] + 2.0 * x[2] + 3.0 * x[3] - 1.0;
        f[3] = x[0] * x[0] + 3.0 * x[1] * x[1] + 2.0 * x[2] + 3.0 * x[3] - 3.0;
    };
    let jac = |x: &[f64], j: &mut [f64]| {
        j.copy_from_slice(&[
            6.0 * x[0] + 2.0 * x[1],
            2.0 * x[0] + 4.0 * x[1],
            1.0,
            3.0,
            4.0 * x[0] + 1.0,
            2.0 * x[1],
            3.0,
            2.0,
            6.0 * x[0] + x[1],
            x[0] + 4.0 * x[1],
            2.0,
            3.0,
            2.0 * x[0],
            6.0 * x[1],
            2.0,
            3.0,
        ]);
    };
    Problem {
        name: "josephy",
        lower: vec![0.0; 4],
        upper: vec![INF; 4],
        f: Box::new(f),
        jac: Box::new(jac),
        starts: mcplib_josephy_kojshin_starts(),
        known: Known::Points(vec![KnownPoint {
            z: vec![6f64.sqrt() / 2.0, 0.0, 0.0, 0.5],
            rounding: 0.0,
        }]),
        match_tol: 1e-6,
    }
}

/// Mathiesen's Walrasian equilibrium model: L. Mathiesen, "An algorithm
/// based on a sequence of linear complementarity problems applied to a
/// Walrasian equilibrium model: an example", Math. Programming 37 (1987)
/// 1-18 (MCPLIB `mathisum`/`mathinum` are its price-normalised variants).
/// One activity `y` with technology `(1, -1, -1)`, three goods with prices
/// `p`, budget shares `s = (0.9, 0.1, 0)`, endowments `b = (0, 5, 3)`;
/// `z = (y, p1, p2, p3) >= 0` and
/// `F = (p2 + p3 - p1, y - s1 b.p / p1, 5 - y - s2 b.p / p2, 3 - y)`.
/// Prices are homogeneous of degree zero, so the solution set is the ray
/// `{(3, 6t, t, 5t) : t > 0}` (the published equilibrium is `y* = 3`,
/// `p* = (6, 1, 5)`): a non-unique solution set. Start: `e`, the customary
/// start for this problem (no primary source for it was found).
fn mathiesen() -> Problem {
    mathiesen_model(false)
}

/// Mathiesen's model with good 1 as numeraire: `p1` fixed at 1 by the bounds
/// `1 <= p1 <= 1` (a fixed variable, whose `F` is left free), the variant
/// MCPLIB calls `mathinum`. The unique solution is `(3, 1, 1/6, 5/6)`.
/// Start: `e`.
fn mathiesen_numeraire() -> Problem {
    mathiesen_model(true)
}

/// [`mathiesen`] (`numeraire = false`) or [`mathiesen_numeraire`].
fn mathiesen_model(numeraire: bool) -> Problem {
    let f = |z: &[f64], f: &mut [f64]| {
        let (y, p1, p2, p3) = (z[0], z[1], z[2], z[3]);
        let income = 5.0 * p2 + 3.0 * p3;
        f[0] = p2 + p3 - p1;
        f[1] = y - 0.9 * income / p1;
        f[2] = 5.0 - y - 0.1 * income / p2;
        f[3] = 3.0 - y;
    };
    let jac = |z: &[f64], j: &mut [f64]| {
        let (p1, p2, p3) = (z[1], z[2], z[3]);
        let income = 5.0 * p2 + 3.0 * p3;
        j.copy_from_slice(&[
            0.0,
            -1.0,
            1.0,
            1.0,
            1.0,
            0.9 * income / (p1 * p1),
            -4.5 / p1,
            -2.7 / p1,
            -1.0,
            0.0,
            0.3 * p3 / (p2 * p2),
            -0.3 / p2,
            -1.0,
            0.0,
            0.0,
            0.0,
        ]);
    };
    let (name, lower, upper, known) = if numeraire {
        (
            "mathiesen_num",
            vec![0.0, 1.0, 0.0, 0.0],
            vec![INF, 1.0, INF, INF],
            Known::Points(vec![KnownPoint {
                z: vec![3.0, 1.0, 1.0 / 6.0, 5.0 / 6.0],
                rounding: 0.0,
            }]),
        )
    } else {
        (
            "mathiesen",
            vec![0.0; 4],
            vec![INF; 4],
            Known::Set {
                distance: |z| {
                    // Closest ray point in the price coordinates: t = p.(6,1,5) / 62.
                    let t = (6.0 * z[1] + z[2] + 5.0 * z[3]) / 62.0;
                    if t <= 0.0 {
                        return INF;
                    }
                    let ray = [3.0, 6.0 * t, t, 5.0 * t];
                    max_diff(z, &ray) / t.max(1.0)
                },
                members: vec![vec![3.0, 6.0, 1.0, 5.0], vec![3.0, 0.6, 0.1, 0.5]],
            },
        )
    };
    Problem {
        name,
        lower,
        upper,
        f: Box::new(f),
        jac: Box::new(jac),
        starts: vec![Start {
            label: "e",
            z0: vec![1.0; 4],
        }],
        known,
        match_tol: 1e-6,
    }
}

/// The 5-firm Nash-Cournot oligopoly of F. H. Murphy, H. D. Sherali and
/// A. L. Soyster, "A mathematical programming approach for determining
/// oligopolistic market equilibrium", Math. Programming 24 (1982) 92-106
/// (also P. T. Harker, Math. Programming 41 (1988) 29-59; MCPLIB `nash` is
/// Harker's 10-firm version). Firm `i` has marginal cost
/// `c_i + (q_i / L)^(1/beta_i)` and faces inverse demand
/// `p(Q) = 5000^(1/eta) Q^(-1/eta)`; `F_i = c_i + (q_i/L)^(1/beta_i) - p(Q) - q_i p'(Q)`,
/// `q >= 0`, with `c = (10, 8, 6, 4, 2)`, `beta = (1.2, 1.1, 1, 0.9, 0.8)`,
/// `L = 5`, `eta = 1.1`. Published solution (3 decimals):
/// `(36.912, 41.842, 43.705, 42.665, 39.182)`; with this `F` it is only
/// accurate to about `0.03` (its `F` is up to `6e-3`), and refining it gives
/// `(36.9325, 41.8181, 43.7066, 42.6592, 39.1790)`. Starts: `e` (the GAMS model
/// library's NASH model sets `q.l = 1`) and `10e` (common in the
/// variational inequality literature; not checked against a primary source).
fn nash_cournot() -> Problem {
    const C: [f64; 5] = [10.0, 8.0, 6.0, 4.0, 2.0];
    const BETA: [f64; 5] = [1.2, 1.1, 1.0, 0.9, 0.8];
    const L: f64 = 5.0;
    const ETA: f64 = 1.1;
    // p(Q), p'(Q), p''(Q).
    fn demand(q_total: f64) -> (f64, f64, f64) {
        let p = 5000f64.powf(1.0 / ETA) * q_total.powf(-1.0 / ETA);
        let dp = -p / (ETA * q_total);
        let ddp = p * (1.0 + ETA) / (ETA * ETA * q_total * q_total);
        (p, dp, ddp)
    }
    let f = |q: &[f64], f: &mut [f64]| {
        let (p, dp, _) = demand(q.iter().sum());
        for i in 0..5 {
            f[i] = C[i] + (q[i] / L).powf(1.0 / BETA[i]) - p - q[i] * dp;
        }
    };
    let jac = |q: &[f64], j: &mut [f64]| {
        let (_, dp, ddp) = demand(q.iter().sum());
        for i in 0..5 {
            for k in 0..5 {
                // d/dq_k of -p - q_i p' is -p' - [i = k] p' - q_i p''.
                let mut v = -dp - q[i] * ddp;
                if i == k {
                    v += -dp + (q[i] / L).powf(1.0 / BETA[i] - 1.0) / (BETA[i] * L);
                }
                j[i * 5 + k] = v;
            }
        }
    };
    Problem {
        name: "nash5",
        lower: vec![0.0; 5],
        upper: vec![INF; 5],
        f: Box::new(f),
        jac: Box::new(jac),
        starts: vec![
            Start {
                label: "e",
                z0: vec![1.0; 5],
            },
            Start {
                label: "10e",
                z0: vec![10.0; 5],
            },
        ],
        known: Known::Points(vec![KnownPoint {
            z: vec![36.912, 41.842, 43.705, 42.665, 39.182],
            // Not accurate to its 3 decimals: F there is up to 6e-3, and the
            // refined solution is up to 0.024 away (the Jacobian's smallest
            // eigenvalue is about 0.25).
            rounding: 0.03,
        }]),
        match_tol: 1e-6,
    }
}

/// Billups' one-dimensional NCP (MCPLIB `billups`): S. C. Billups,
/// "Algorithms for complementarity problems and generalized equations",
/// PhD thesis, Univ. of Wisconsin-Madison (1995); also Miranda and Fackler,
/// "Applied Computational Economics and Finance" (2002), p. 51.
/// `F(x) = (x - 1)^2 - 1.01`, `x >= 0`; the only solution is
/// `1 + sqrt(1.01)`, and the merit function has a local minimiser near
/// `x = 0` (`F(0) = -0.01`) that is not a solution. Starts: `0` (CompEcon's
/// `demslv09`), `0.1` (NLsolve.jl's `difficult_mcp` test), `3` (Pyomo's
/// MCPLIB port, whose comment says it helps PATH).
fn billups() -> Problem {
    Problem {
        name: "billups",
        lower: vec![0.0],
        upper: vec![INF],
        f: Box::new(|x, f| f[0] = (x[0] - 1.0).powi(2) - 1.01),
        jac: Box::new(|x, j| j[0] = 2.0 * (x[0] - 1.0)),
        starts: vec![
            Start {
                label: "0",
                z0: vec![0.0],
            },
            Start {
                label: "0.1",
                z0: vec![0.1],
            },
            Start {
                label: "3",
                z0: vec![3.0],
            },
        ],
        known: Known::Points(vec![KnownPoint {
            z: vec![1.0 + 1.01f64.sqrt()],
            rounding: 0.0,
        }]),
        match_tol: 1e-6,
    }
}

/// An LCP `0 <= z ⟂ M z + q >= 0` with dense row-major `M`.
fn lcp(
    name: &'static str,
    m: Vec<f64>,
    q: Vec<f64>,
    starts: Vec<Start>,
    solution: Vec<f64>,
) -> Problem {
    let n = q.len();
    let m2 = m.clone();
    Problem {
        name,
        lower: vec![0.0; n],
        upper: vec![INF; n],
        f: Box::new(move |z, f| {
            for r in 0..n {
                f[r] = q[r] + (0..n).map(|c| m[r * n + c] * z[c]).sum::<f64>();
            }
        }),
        jac: Box::new(move |_z, j| j.copy_from_slice(&m2)),
        starts,
        known: Known::Points(vec![KnownPoint {
            z: solution,
            rounding: 0.0,
        }]),
        match_tol: 1e-6,
    }
}

/// Dimension of the LCP families below.
const LCP_N: usize = 8;

/// Lower triangular `n x n` with `diag` on the diagonal and `below` under it.
fn lower_triangular(n: usize, diag: f64, below: f64) -> Vec<f64> {
    let mut m = vec![0.0; n * n];
    for r in 0..n {
        for c in 0..=r {
            m[r * n + c] = if r == c { diag } else { below };
        }
    }
    m
}

/// Murty's LCP: K. G. Murty, "Computational complexity of complementarity
/// pivot methods", Math. Programming Study 7 (1978) 61-73 (exponential for
/// Lemke's method). `M` lower triangular with 1 on and 2 below the diagonal
/// (a P-matrix), `q = -e`; unique solution `e_1`. Start `0`, as in the
/// `murty.m` generator of Dussault, Frappier and Gilbert's `hnm4lcp` test set.
fn murty() -> Problem {
    let mut e1 = vec![0.0; LCP_N];
    e1[0] = 1.0;
    lcp(
        "murty8",
        lower_triangular(LCP_N, 1.0, 2.0),
        vec![-1.0; LCP_N],
        vec![Start {
            label: "0",
            z0: vec![0.0; LCP_N],
        }],
        e1,
    )
}

/// Fathi's LCP: Y. Fathi, "Computational complexity of LCPs associated with
/// positive definite symmetric matrices", Math. Programming 17 (1979)
/// 335-344. `M = T T'` with `T` lower triangular, 1 on and 2 below the
/// diagonal (symmetric positive definite, badly conditioned), `q = -e`;
/// unique solution `e_1`. Start `0` (as in `hnm4lcp`'s `fathi.m`).
fn fathi() -> Problem {
    let n = LCP_N;
    let t = lower_triangular(n, 1.0, 2.0);
    let mut m = vec![0.0; n * n];
    for r in 0..n {
        for c in 0..n {
            m[r * n + c] = (0..n).map(|k| t[r * n + k] * t[c * n + k]).sum();
        }
    }
    let mut e1 = vec![0.0; n];
    e1[0] = 1.0;
    lcp(
        "fathi8",
        m,
        vec![-1.0; n],
        vec![Start {
            label: "0",
            z0: vec![0.0; n],
        }],
        e1,
    )
}

/// `M = 2I - tril(ones)` of Csizmadia's LCP: 1 on the diagonal, -1 below,
/// 0 above (an M-matrix, hence a P-matrix, with exponential handicap; see
/// E. de Klerk and M. E.-Nagy, Math. Programming 129 (2011) 383-402).
fn csizmadia_matrix(n: usize) -> Vec<f64> {
    lower_triangular(n, 1.0, -1.0)
}

/// Csizmadia's LCP, variant of Z. Darvay, T. Illés, J. Povh and P. R. Rigó,
/// SIAM J. Optim. 30 (2020) 2628-2658 (variant 0 of `hnm4lcp`'s
/// `csizmadia.m`): `q = e - M e = (0, 1, ..., n-1)`, unique solution `z = 0`,
/// which is degenerate (`z_1 = 0` with `w_1 = 0`: strict complementarity
/// fails). Start `e`.
fn csizmadia_degenerate() -> Problem {
    let n = LCP_N;
    let m = csizmadia_matrix(n);
    let q: Vec<f64> = (0..n)
        .map(|r| 1.0 - (0..n).map(|c| m[r * n + c]).sum::<f64>())
        .collect();
    lcp(
        "csizmadia8_deg",
        m,
        q,
        vec![Start {
            label: "e",
            z0: vec![1.0; n],
        }],
        vec![0.0; n],
    )
}

/// Csizmadia's LCP with `q = e - x* - M x*` for `x* = (1, 0, 1, 0, ...)`
/// (variants 1 and 2 of `hnm4lcp`'s `csizmadia.m`, by J. Ch. Gilbert): unique,
/// non-degenerate solution `x*` with `w* = (0, 1, 0, 1, ...)`. Starts `e`
/// (variant 1) and `0` (variant 2).
fn csizmadia_alternating() -> Problem {
    let n = LCP_N;
    let m = csizmadia_matrix(n);
    let x: Vec<f64> = (0..n).map(|i| ((i + 1) % 2) as f64).collect();
    let q: Vec<f64> = (0..n)
        .map(|r| 1.0 - x[r] - (0..n).map(|c| m[r * n + c] * x[c]).sum::<f64>())
        .collect();
    lcp(
        "csizmadia8_alt",
        m,
        q,
        vec![
            Start {
                label: "e",
                z0: vec![1.0; n],
            },
            Start {
                label: "0",
                z0: vec![0.0; n],
            },
        ],
        x,
    )
}

/// Hock-Schittkowski problem 1 (W. Hock and K. Schittkowski, "Test Examples
/// for Nonlinear Programming Codes", LNEMS 187, Springer 1981): Rosenbrock's
/// function with the bound `x2 >= -1.5`, as the MCP `grad f(x) ⟂ x` on that
/// box (`x1` free). Start `(-2, 1)`; solution `(1, 1)` (bound inactive).
fn hs001() -> Problem {
    Problem {
        name: "hs001",
        lower: vec![-INF, -1.5],
        upper: vec![INF, INF],
        f: Box::new(|x, f| {
            f[0] = -400.0 * x[0] * (x[1] - x[0] * x[0]) - 2.0 * (1.0 - x[0]);
            f[1] = 200.0 * (x[1] - x[0] * x[0]);
        }),
        jac: Box::new(|x, j| {
            j.copy_from_slice(&[
                1200.0 * x[0] * x[0] - 400.0 * x[1] + 2.0,
                -400.0 * x[0],
                -400.0 * x[0],
                200.0,
            ]);
        }),
        starts: vec![Start {
            label: "HS",
            z0: vec![-2.0, 1.0],
        }],
        known: Known::Points(vec![KnownPoint {
            z: vec![1.0, 1.0],
            rounding: 0.0,
        }]),
        match_tol: 1e-6,
    }
}

/// Hock-Schittkowski problem 4: `min (x1 + 1)^3 / 3 + x2` on `x1 >= 1`,
/// `x2 >= 0` (non-zero lower bound), as `grad f ⟂ x`. Start
/// `(1.125, 0.125)`; solution `(1, 0)` with both bounds strictly active
/// (`grad f = (4, 1)`).
fn hs004() -> Problem {
    Problem {
        name: "hs004",
        lower: vec![1.0, 0.0],
        upper: vec![INF, INF],
        f: Box::new(|x, f| {
            f[0] = (x[0] + 1.0).powi(2);
            f[1] = 1.0;
        }),
        jac: Box::new(|x, j| j.copy_from_slice(&[2.0 * (x[0] + 1.0), 0.0, 0.0, 0.0])),
        starts: vec![Start {
            label: "HS",
            z0: vec![1.125, 0.125],
        }],
        known: Known::Points(vec![KnownPoint {
            z: vec![1.0, 0.0],
            rounding: 0.0,
        }]),
        match_tol: 1e-6,
    }
}

/// Hock-Schittkowski problem 5: `min sin(x1 + x2) + (x1 - x2)^2 - 1.5 x1 +
/// 2.5 x2 + 1` on the box `-1.5 <= x1 <= 4`, `-3 <= x2 <= 3` (two-sided
/// bounds), as `grad f ⟂ x`. Start `(0, 0)`; solution
/// `(1/2 - pi/3, -1/2 - pi/3)` (interior).
fn hs005() -> Problem {
    use std::f64::consts::PI;
    Problem {
        name: "hs005",
        lower: vec![-1.5, -3.0],
        upper: vec![4.0, 3.0],
        f: Box::new(|x, f| {
            let c = (x[0] + x[1]).cos();
            f[0] = c + 2.0 * (x[0] - x[1]) - 1.5;
            f[1] = c - 2.0 * (x[0] - x[1]) + 2.5;
        }),
        jac: Box::new(|x, j| {
            let s = (x[0] + x[1]).sin();
            j.copy_from_slice(&[-s + 2.0, -s - 2.0, -s - 2.0, -s + 2.0]);
        }),
        starts: vec![Start {
            label: "HS",
            z0: vec![0.0, 0.0],
        }],
        known: Known::Points(vec![KnownPoint {
            z: vec![0.5 - PI / 3.0, -0.5 - PI / 3.0],
            rounding: 0.0,
        }]),
        match_tol: 1e-6,
    }
}

/// KKT system of Hock-Schittkowski problem 32:
/// `min (x1 + 3 x2 + x3)^2 + 4 (x1 - x2)^2` s.t.
/// `g = 6 x2 + 4 x3 - x1^3 - 3 >= 0`, `h = x1 + x2 + x3 - 1 = 0`, `x >= 0`.
/// MCP in `(x, lambda >= 0, mu free)`: `grad f - lambda grad g - mu grad h ⟂ x`,
/// `g ⟂ lambda`, `h ⟂ mu`. Start `(0.1, 0.7, 0.2)` with zero multipliers;
/// solution `x = (0, 0, 1)`, `lambda = 0`, `mu = 2`, where `x1 = 0` has a
/// zero multiplier: strict complementarity fails (listed as a non-strictly
/// complementary problem in the `zocou/Strict-complementarity` collection).
fn hs032() -> Problem {
    Problem {
        name: "hs032_kkt",
        lower: vec![0.0, 0.0, 0.0, 0.0, -INF],
        upper: vec![INF; 5],
        f: Box::new(|z, f| {
            let (x1, x2, x3, lam, mu) = (z[0], z[1], z[2], z[3], z[4]);
            let s = x1 + 3.0 * x2 + x3;
            let d = x1 - x2;
            f[0] = 2.0 * s + 8.0 * d - lam * (-3.0 * x1 * x1) - mu;
            f[1] = 6.0 * s - 8.0 * d - lam * 6.0 - mu;
            f[2] = 2.0 * s - lam * 4.0 - mu;
            f[3] = 6.0 * x2 + 4.0 * x3 - x1.powi(3) - 3.0;
            f[4] = x1 + x2 + x3 - 1.0;
        }),
        jac: Box::new(|z, j| {
            let (x1, lam) = (z[0], z[3]);
            j.copy_from_slice(&[
                10.0 + 6.0 * lam * x1,
                -2.0,
                2.0,
                3.0 * x1 * x1,
                -1.0,
                -2.0,
                26.0,
                6.0,
                -6.0,
                -1.0,
                2.0,
                6.0,
                2.0,
                -4.0,
                -1.0,
                -3.0 * x1 * x1,
                6.0,
                4.0,
                0.0,
                0.0,
                1.0,
                1.0,
                1.0,
                0.0,
                0.0,
            ]);
        }),
        starts: vec![Start {
            label: "HS",
            z0: vec![0.1, 0.7, 0.2, 0.0, 0.0],
        }],
        known: Known::Points(vec![KnownPoint {
            z: vec![0.0, 0.0, 1.0, 0.0, 2.0],
            rounding: 0.0,
        }]),
        match_tol: 1e-6,
    }
}

/// KKT system of Hock-Schittkowski problem 35 (a convex QP):
/// `min 9 - 8 x1 - 6 x2 - 4 x3 + 2 x1^2 + 2 x2^2 + x3^2 + 2 x1 x2 + 2 x1 x3`
/// s.t. `g = 3 - x1 - x2 - 2 x3 >= 0`, `x >= 0`; an LCP in `(x, lambda)`.
/// Start `(0.5, 0.5, 0.5)` with `lambda = 0`; solution
/// `x = (4/3, 7/9, 4/9)`, `lambda = 2/9`.
fn hs035() -> Problem {
    Problem {
        name: "hs035_kkt",
        lower: vec![0.0; 4],
        upper: vec![INF; 4],
        f: Box::new(|z, f| {
            let (x1, x2, x3, lam) = (z[0], z[1], z[2], z[3]);
            f[0] = -8.0 + 4.0 * x1 + 2.0 * x2 + 2.0 * x3 + lam;
            f[1] = -6.0 + 2.0 * x1 + 4.0 * x2 + lam;
            f[2] = -4.0 + 2.0 * x1 + 2.0 * x3 + 2.0 * lam;
            f[3] = 3.0 - x1 - x2 - 2.0 * x3;
        }),
        jac: Box::new(|_z, j| {
            j.copy_from_slice(&[
                4.0, 2.0, 2.0, 1.0, 2.0, 4.0, 0.0, 1.0, 2.0, 0.0, 2.0, 2.0, -1.0, -1.0, -2.0, 0.0,
            ]);
        }),
        starts: vec![Start {
            label: "HS",
            z0: vec![0.5, 0.5, 0.5, 0.0],
        }],
        known: Known::Points(vec![KnownPoint {
            z: vec![4.0 / 3.0, 7.0 / 9.0, 4.0 / 9.0, 2.0 / 9.0],
            rounding: 0.0,
        }]),
        match_tol: 1e-6,
    }
}

/// Hock-Schittkowski problem 38 (Colville's problem 4, Wood's function) on
/// the box `-10 <= x <= 10`, as `grad f ⟂ x` (two-sided bounds). Start
/// `(-3, -1, -3, -1)`; minimiser `(1, 1, 1, 1)`. Wood's function also has a
/// non-optimal stationary point near `(-0.9680, 0.9471, -0.9695, 0.9512)`,
/// a saddle (the Hessian there has a negative determinant) and, being
/// interior with `grad f = 0`, a second solution of this MCP. Its values
/// here are 4 decimals of the point the solver reached from the HS start,
/// refined independently by [`refine_on_free_components`].
fn hs038() -> Problem {
    Problem {
        name: "hs038",
        lower: vec![-10.0; 4],
        upper: vec![10.0; 4],
        f: Box::new(|x, f| {
            f[0] = -400.0 * x[0] * (x[1] - x[0] * x[0]) - 2.0 * (1.0 - x[0]);
            f[1] = 200.0 * (x[1] - x[0] * x[0]) + 20.2 * (x[1] - 1.0) + 19.8 * (x[3] - 1.0);
            f[2] = -360.0 * x[2] * (x[3] - x[2] * x[2]) - 2.0 * (1.0 - x[2]);
            f[3] = 180.0 * (x[3] - x[2] * x[2]) + 20.2 * (x[3] - 1.0) + 19.8 * (x[1] - 1.0);
        }),
        jac: Box::new(|x, j| {
            j.copy_from_slice(&[
                1200.0 * x[0] * x[0] - 400.0 * x[1] + 2.0,
                -400.0 * x[0],
                0.0,
                0.0,
                -400.0 * x[0],
                220.2,
                0.0,
                19.8,
                0.0,
                0.0,
                1080.0 * x[2] * x[2] - 360.0 * x[3] + 2.0,
                -360.0 * x[2],
                0.0,
                19.8,
                -360.0 * x[2],
                200.2,
            ]);
        }),
        starts: vec![Start {
            label: "HS",
            z0: vec![-3.0, -1.0, -3.0, -1.0],
        }],
        known: Known::Points(vec![
            KnownPoint {
                z: vec![1.0; 4],
                rounding: 0.0,
            },
            KnownPoint {
                z: vec![-0.9680, 0.9471, -0.9695, 0.9512],
                rounding: 1e-4,
            },
        ]),
        match_tol: 1e-6,
    }
}

/// KKT system of Hock-Schittkowski problem 71:
/// `min x1 x4 (x1 + x2 + x3) + x3` s.t. `g = x1 x2 x3 x4 - 25 >= 0`,
/// `h = x1^2 + x2^2 + x3^2 + x4^2 - 40 = 0`, `1 <= x <= 5`. MCP in
/// `(x in [1, 5]^4, lambda >= 0, mu free)`:
/// `grad f - lambda grad g - mu grad h ⟂ x`, `g ⟂ lambda`, `h ⟂ mu`
/// (box, nonnegative and free variables together). Start `(1, 5, 5, 1)` with
/// zero multipliers; published solution
/// `x* = (1, 4.74299963, 3.82114998, 1.37940829)` (8 decimals, as in the HS
/// collection and Ipopt's documentation), with `x1` at its lower bound; the
/// multipliers `(lambda, mu) = (0.55229366, -0.16146857)` solve the
/// stationarity rows of `x2`, `x3` at `x*`.
fn hs071() -> Problem {
    Problem {
        name: "hs071_kkt",
        lower: vec![1.0, 1.0, 1.0, 1.0, 0.0, -INF],
        upper: vec![5.0, 5.0, 5.0, 5.0, INF, INF],
        f: Box::new(|z, f| {
            let (x1, x2, x3, x4, lam, mu) = (z[0], z[1], z[2], z[3], z[4], z[5]);
            let grad_f = [
                x4 * (2.0 * x1 + x2 + x3),
                x1 * x4,
                x1 * x4 + 1.0,
                x1 * (x1 + x2 + x3),
            ];
            let grad_g = [x2 * x3 * x4, x1 * x3 * x4, x1 * x2 * x4, x1 * x2 * x3];
            for i in 0..4 {
                f[i] = grad_f[i] - lam * grad_g[i] - mu * 2.0 * z[i];
            }
            f[4] = x1 * x2 * x3 * x4 - 25.0;
            f[5] = x1 * x1 + x2 * x2 + x3 * x3 + x4 * x4 - 40.0;
        }),
        jac: Box::new(|z, j| {
            let (x1, x2, x3, x4, lam, mu) = (z[0], z[1], z[2], z[3], z[4], z[5]);
            // Hessian of f.
            let hf = [
                [2.0 * x4, x4, x4, 2.0 * x1 + x2 + x3],
                [x4, 0.0, 0.0, x1],
                [x4, 0.0, 0.0, x1],
                [2.0 * x1 + x2 + x3, x1, x1, 0.0],
            ];
            // Hessian of g.
            let hg = [
                [0.0, x3 * x4, x2 * x4, x2 * x3],
                [x3 * x4, 0.0, x1 * x4, x1 * x3],
                [x2 * x4, x1 * x4, 0.0, x1 * x2],
                [x2 * x3, x1 * x3, x1 * x2, 0.0],
            ];
            let grad_g = [x2 * x3 * x4, x1 * x3 * x4, x1 * x2 * x4, x1 * x2 * x3];
            for r in 0..4 {
                for c in 0..4 {
                    let h_h = if r == c { 2.0 } else { 0.0 };
                    j[r * 6 + c] = hf[r][c] - lam * hg[r][c] - mu * h_h;
                }
                j[r * 6 + 4] = -grad_g[r];
                j[r * 6 + 5] = -2.0 * z[r];
                j[4 * 6 + r] = grad_g[r];
                j[5 * 6 + r] = 2.0 * z[r];
            }
            for c in 4..6 {
                j[4 * 6 + c] = 0.0;
                j[5 * 6 + c] = 0.0;
            }
        }),
        starts: vec![Start {
            label: "HS",
            z0: vec![1.0, 5.0, 5.0, 1.0, 0.0, 0.0],
        }],
        known: Known::Points(vec![KnownPoint {
            z: vec![
                1.0,
                4.74299963,
                3.82114998,
                1.37940829,
                0.55229366,
                -0.16146857,
            ],
            rounding: 1e-7,
        }]),
        match_tol: 1e-6,
    }
}

/// Powell's singular function (J. J. Moré, B. S. Garbow and K. E. Hillstrom,
/// "Testing unconstrained optimization software", ACM TOMS 7 (1981) 17-41,
/// problem 13) as a square system (all variables free):
/// `F = (x1 + 10 x2, sqrt(5) (x3 - x4), (x2 - 2 x3)^2, sqrt(10) (x1 - x4)^2)`.
/// Start `(3, -1, 0, 1)`; the root `0` has a singular Jacobian, so Newton
/// converges only linearly and the match tolerance is `1e-3` (a residual of
/// `1e-8` only bounds `|x2 - 2 x3|` by `1e-4`).
fn powell_singular() -> Problem {
    let s5 = 5f64.sqrt();
    let s10 = 10f64.sqrt();
    Problem {
        name: "powell_singular",
        lower: vec![-INF; 4],
        upper: vec![INF; 4],
        f: Box::new(move |x, f| {
            f[0] = x[0] + 10.0 * x[1];
            f[1] = s5 * (x[2] - x[3]);
            f[2] = (x[1] - 2.0 * x[2]).powi(2);
            f[3] = s10 * (x[0] - x[3]).powi(2);
        }),
        jac: Box::new(move |x, j| {
            let a = 2.0 * (x[1] - 2.0 * x[2]);
            let b = 2.0 * s10 * (x[0] - x[3]);
            j.copy_from_slice(&[
                1.0,
                10.0,
                0.0,
                0.0,
                0.0,
                0.0,
                s5,
                -s5,
                0.0,
                a,
                -2.0 * a,
                0.0,
                b,
                0.0,
                0.0,
                -b,
            ]);
        }),
        starts: vec![Start {
            label: "MGH",
            z0: vec![3.0, -1.0, 0.0, 1.0],
        }],
        known: Known::Points(vec![KnownPoint {
            z: vec![0.0; 4],
            rounding: 0.0,
        }]),
        match_tol: 1e-3,
    }
}

/// Powell's badly scaled function (Moré, Garbow and Hillstrom 1981,
/// problem 3): `F = (1e4 x1 x2 - 1, exp(-x1) + exp(-x2) - 1.0001)`, free.
/// Start `(0, 1)`; published root `(1.098159e-5, 9.106146)` (7 digits).
fn powell_badly_scaled() -> Problem {
    Problem {
        name: "powell_badly_scaled",
        lower: vec![-INF; 2],
        upper: vec![INF; 2],
        f: Box::new(|x, f| {
            f[0] = 1e4 * x[0] * x[1] - 1.0;
            f[1] = (-x[0]).exp() + (-x[1]).exp() - 1.0001;
        }),
        jac: Box::new(|x, j| {
            j.copy_from_slice(&[1e4 * x[1], 1e4 * x[0], -(-x[0]).exp(), -(-x[1]).exp()]);
        }),
        starts: vec![Start {
            label: "MGH",
            z0: vec![0.0, 1.0],
        }],
        known: Known::Points(vec![KnownPoint {
            z: vec![1.098159e-5, 9.106146],
            rounding: 1e-6,
        }]),
        match_tol: 1e-6,
    }
}

/// Rosenbrock's function as a system (Moré, Garbow and Hillstrom 1981,
/// problem 1): `F = (10 (x2 - x1^2), 1 - x1)`, free. Start `(-1.2, 1)`;
/// root `(1, 1)`.
fn rosenbrock() -> Problem {
    Problem {
        name: "rosenbrock",
        lower: vec![-INF; 2],
        upper: vec![INF; 2],
        f: Box::new(|x, f| {
            f[0] = 10.0 * (x[1] - x[0] * x[0]);
            f[1] = 1.0 - x[0];
        }),
        jac: Box::new(|x, j| j.copy_from_slice(&[-20.0 * x[0], 10.0, -1.0, 0.0])),
        starts: vec![Start {
            label: "MGH",
            z0: vec![-1.2, 1.0],
        }],
        known: Known::Points(vec![KnownPoint {
            z: vec![1.0, 1.0],
            rounding: 0.0,
        }]),
        match_tol: 1e-6,
    }
}

/// Freudenstein and Roth's function (Moré, Garbow and Hillstrom 1981,
/// problem 2): `F = (-13 + x1 + ((5 - x2) x2 - 2) x2,
/// -29 + x1 + ((x2 + 1) x2 - 14) x2)`, free. Start `(0.5, -2)`; root
/// `(5, 4)`. The least-squares merit also has a local minimiser near
/// `(11.41, -0.8968)` that is not a root, which attracts descent methods.
fn freudenstein_roth() -> Problem {
    Problem {
        name: "freudenstein_roth",
        lower: vec![-INF; 2],
        upper: vec![INF; 2],
        f: Box::new(|x, f| {
            f[0] = -13.0 + x[0] + ((5.0 - x[1]) * x[1] - 2.0) * x[1];
            f[1] = -29.0 + x[0] + ((x[1] + 1.0) * x[1] - 14.0) * x[1];
        }),
        jac: Box::new(|x, j| {
            j.copy_from_slice(&[
                1.0,
                10.0 * x[1] - 3.0 * x[1] * x[1] - 2.0,
                1.0,
                3.0 * x[1] * x[1] + 2.0 * x[1] - 14.0,
            ]);
        }),
        starts: vec![Start {
            label: "MGH",
            z0: vec![0.5, -2.0],
        }],
        known: Known::Points(vec![KnownPoint {
            z: vec![5.0, 4.0],
            rounding: 0.0,
        }]),
        match_tol: 1e-6,
    }
}

/// Every corpus problem.
fn corpus() -> Vec<Problem> {
    vec![
        kojima_shindo(),
        josephy(),
        mathiesen(),
        mathiesen_numeraire(),
        nash_cournot(),
        billups(),
        murty(),
        fathi(),
        csizmadia_degenerate(),
        csizmadia_alternating(),
        hs001(),
        hs004(),
        hs005(),
        hs032(),
        hs035(),
        hs038(),
        hs071(),
        powell_singular(),
        powell_badly_scaled(),
        rosenbrock(),
        freudenstein_roth(),
    ]
}

/// The (problem, start) pairs the default solver solved, at a known
/// solution, when this corpus was written. A pair dropping out of this list
/// is a regression; a pair joining it is printed by
/// [`default_solver_from_every_published_start`] (add it here and to
/// `docs/mcp-corpus.md`).
const EXPECTED_SOLVED: &[(&str, &str)] = &[
    ("kojshin", "run1"),
    ("kojshin", "run2"),
    ("kojshin", "run3"),
    ("kojshin", "run4"),
    ("kojshin", "run5"),
    // Solved by a restart (SolverSettings::restarts), not the first attempt.
    ("kojshin", "run6"),
    ("kojshin", "run7"),
    ("kojshin", "run8"),
    ("josephy", "run1"),
    ("josephy", "run2"),
    // By a restart.
    ("josephy", "run3"),
    ("josephy", "run4"),
    ("josephy", "run5"),
    ("josephy", "run6"),
    ("josephy", "run7"),
    ("josephy", "run8"),
    ("mathiesen_num", "e"),
    ("nash5", "e"),
    ("nash5", "10e"),
    // From 0 and 0.1 by the interior-point restart, after the semismooth
    // attempts stall at the merit's local minimiser.
    ("billups", "0"),
    ("billups", "0.1"),
    ("billups", "3"),
    ("murty8", "0"),
    ("fathi8", "0"),
    ("csizmadia8_deg", "e"),
    ("csizmadia8_alt", "e"),
    ("csizmadia8_alt", "0"),
    ("hs001", "HS"),
    ("hs004", "HS"),
    ("hs005", "HS"),
    ("hs032_kkt", "HS"),
    ("hs035_kkt", "HS"),
    ("hs038", "HS"),
    ("hs071_kkt", "HS"),
    ("powell_singular", "MGH"),
    ("powell_badly_scaled", "MGH"),
    ("rosenbrock", "MGH"),
    // By a restart (from the origin: the published start stalls at a local
    // minimiser of the merit).
    ("freudenstein_roth", "MGH"),
];

/// (problem, start) pairs where the default solver returns `Solved` at a
/// point that is not a solution of the problem (see `docs/mcp-corpus.md`).
/// Any other wrong `Solved` fails [`default_solver_from_every_published_start`].
const KNOWN_WRONG_SOLVED: &[(&str, &str)] = &[("mathiesen", "e")];

// --------------------------------------------------------------------- tests

/// Points at which the Jacobian is checked: every start and every reference
/// solution, each also shifted by a small, component-dependent amount (so
/// that zeros of a start do not hide a wrong coefficient).
fn fd_points(p: &Problem) -> Vec<Vec<f64>> {
    let mut points: Vec<Vec<f64>> = p.starts.iter().map(|s| s.z0.clone()).collect();
    points.extend(p.reference_points());
    let shifted: Vec<Vec<f64>> = points
        .iter()
        .map(|z| {
            z.iter()
                .enumerate()
                .map(|(i, v)| v + 0.05 * (1.0 + i as f64) * (1.0 + 0.1 * v.abs()))
                .collect()
        })
        .collect();
    points.extend(shifted);
    points
}

#[test]
fn jacobians_match_central_differences() {
    for p in corpus() {
        let n = p.n();
        for z in fd_points(&p) {
            let jac = p.jacobian(&z);
            for c in 0..n {
                let h = 1e-6 * (1.0 + z[c].abs());
                let (mut zp, mut zm) = (z.clone(), z.clone());
                zp[c] += h;
                zm[c] -= h;
                let (fp, fm) = (p.eval(&zp), p.eval(&zm));
                for r in 0..n {
                    let fd = (fp[r] - fm[r]) / (2.0 * h);
                    let exact = jac[r * n + c];
                    assert!(
                        (fd - exact).abs() <= 1e-5 * (1.0 + exact.abs()),
                        "{}: dF{r}/dz{c} at {z:?}: hand-coded {exact}, central difference {fd}",
                        p.name
                    );
                }
            }
        }
    }
}

#[test]
fn published_solutions_satisfy_the_mcp() {
    for p in corpus() {
        match &p.known {
            Known::Points(points) => {
                for kp in points {
                    if kp.rounding == 0.0 {
                        let r = p.residual(&kp.z);
                        assert!(
                            r <= 1e-6,
                            "{}: published {:?} has residual {r}",
                            p.name,
                            kp.z
                        );
                    } else {
                        let refined = refine_on_free_components(&p, &kp.z);
                        let moved = max_diff(&refined, &kp.z);
                        let r = p.residual(&refined);
                        assert!(
                            moved <= kp.rounding && r <= 1e-10,
                            "{}: published {:?} refines to {refined:?} (moved {moved:e}, \
                             rounding {:e}), residual {r:e}",
                            p.name,
                            kp.z,
                            kp.rounding
                        );
                    }
                }
            }
            Known::Set { distance, members } => {
                for m in members {
                    let r = p.residual(m);
                    assert!(r <= 1e-6, "{}: member {m:?} has residual {r}", p.name);
                    assert!(distance(m) <= 1e-12, "{}: member {m:?} off its set", p.name);
                }
            }
        }
    }
}

/// How a solver run ended, judged against the known solutions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Verdict {
    /// `Solved` at the known solution with this index (0 for a solution
    /// set).
    SolvedKnown(usize),
    /// `Solved`, but not at a known solution: a wrong answer, unless the pair
    /// is listed in [`KNOWN_WRONG_SOLVED`].
    SolvedWrong,
    /// Any status other than `Solved`.
    NotSolved,
}

/// One solver run of the corpus.
struct Outcome {
    /// Problem name.
    problem: &'static str,
    /// Dimension.
    n: usize,
    /// Start label.
    start: &'static str,
    /// The solver's report.
    report: SolveReport,
    /// The report judged against the known solutions.
    verdict: Verdict,
}

/// Runs the solver with `settings` from every published start and judges
/// each report. A `Solved` report must also have a residual, recomputed
/// with this file's `F`, within the solver's tolerance (checked here).
fn run_corpus(settings: &SolverSettings) -> Vec<Outcome> {
    let tolerance = settings.tolerance;
    let mut outcomes = Vec::new();
    for p in corpus() {
        for s in &p.starts {
            let report = p.solve(&s.z0, settings);
            let verdict = if report.status == SolveStatus::Solved {
                let r = p.residual(&report.z);
                assert!(
                    r <= tolerance,
                    "{} from {}: Solved but the recomputed residual is {r:e}",
                    p.name,
                    s.label
                );
                match p.matched_known(&report.z) {
                    Some(k) => Verdict::SolvedKnown(k),
                    None => Verdict::SolvedWrong,
                }
            } else {
                Verdict::NotSolved
            };
            outcomes.push(Outcome {
                problem: p.name,
                n: p.n(),
                start: s.label,
                report,
                verdict,
            });
        }
    }
    outcomes
}

/// The pairs of [`EXPECTED_SOLVED`] that `outcomes` did not solve at a
/// known solution.
fn expected_but_not_solved(outcomes: &[Outcome]) -> Vec<&'static (&'static str, &'static str)> {
    EXPECTED_SOLVED
        .iter()
        .filter(|&&(name, start)| {
            !outcomes.iter().any(|o| {
                o.problem == name
                    && o.start == start
                    && matches!(o.verdict, Verdict::SolvedKnown(_))
            })
        })
        .collect()
}

#[test]
fn corpus_is_large_enough_and_expected_pairs_exist() {
    let problems = corpus();
    let pairs: usize = problems.iter().map(|p| p.starts.len()).sum();
    assert!(problems.len() >= 15 && pairs >= 25);
    for &(name, start) in EXPECTED_SOLVED {
        assert!(
            problems
                .iter()
                .any(|p| p.name == name && p.starts.iter().any(|s| s.label == start)),
            "EXPECTED_SOLVED names an unknown pair ({name}, {start})"
        );
    }
}

#[test]
fn default_solver_from_every_published_start() {
    let outcomes = run_corpus(&SolverSettings::default());
    for o in &outcomes {
        let pair = (o.problem, o.start);
        if o.verdict == Verdict::SolvedWrong {
            assert!(
                KNOWN_WRONG_SOLVED.contains(&pair),
                "{} from {}: Solved at {:?}, which is not a known solution",
                o.problem,
                o.start,
                o.report.z
            );
        }
        if matches!(o.verdict, Verdict::SolvedKnown(_)) && !EXPECTED_SOLVED.contains(&pair) {
            println!("newly solved: {pair:?}; add it to EXPECTED_SOLVED and docs/mcp-corpus.md");
        }
        if o.verdict != Verdict::SolvedWrong && KNOWN_WRONG_SOLVED.contains(&pair) {
            println!("no longer a wrong Solved: {pair:?}; remove it from KNOWN_WRONG_SOLVED");
        }
    }
    let regressions = expected_but_not_solved(&outcomes);
    assert!(regressions.is_empty(), "no longer solved: {regressions:?}");
}

#[test]
fn print_markdown_table() {
    let outcomes = run_corpus(&SolverSettings::default());
    println!(
        "| problem | n | start | status | iterations | restarts (the one that solved) | residual | solution reached |"
    );
    println!("|---|---:|---|---|---:|---|---:|---|");
    for o in &outcomes {
        let reached = match o.verdict {
            Verdict::SolvedKnown(k) => format!("known #{}", k + 1),
            Verdict::SolvedWrong => "none: not a solution".to_string(),
            Verdict::NotSolved => "-".to_string(),
        };
        let attempts = &o.report.attempts;
        let restarts = match attempts.last().and_then(|a| a.restart) {
            Some(r) if o.report.is_solved() => format!("{} ({r:?})", attempts.len() - 1),
            _ => format!("{}", attempts.len() - 1),
        };
        println!(
            "| {} | {} | {} | {} | {} | {restarts} | {:.1e} | {reached} |",
            o.problem, o.n, o.start, o.report.status, o.report.iterations, o.report.residual
        );
    }
    let solved = outcomes
        .iter()
        .filter(|o| matches!(o.verdict, Verdict::SolvedKnown(_)))
        .count();
    println!("\n{solved} of {} pairs solved", outcomes.len());
    // The table the docs quote: one row per pair, and at least the expected
    // pairs solved.
    let pairs: usize = corpus().iter().map(|p| p.starts.len()).sum();
    assert_eq!(outcomes.len(), pairs);
    assert!(solved >= EXPECTED_SOLVED.len(), "{solved} solved");
}

/// The interior-point method ([`Method::InteriorPoint`]) from every
/// published start, without restarts: it never returns `Solved` at a point
/// that is not a known solution, and it reaches a known solution from at
/// least every pair the default solver is expected to solve (when written:
/// from all 39 pairs, Billups' problem included).
#[test]
fn interior_point_method_from_every_published_start() {
    let settings = SolverSettings {
        method: Method::InteriorPoint,
        restarts: Vec::new(),
        ..Default::default()
    };
    let outcomes = run_corpus(&settings);
    for o in &outcomes {
        assert!(
            o.verdict != Verdict::SolvedWrong || KNOWN_WRONG_SOLVED.contains(&(o.problem, o.start)),
            "{} from {}: Solved at {:?}, which is not a known solution",
            o.problem,
            o.start,
            o.report.z
        );
        println!(
            "{} from {}: {} in {} iterations",
            o.problem, o.start, o.report.status, o.report.iterations
        );
    }
    let missing = expected_but_not_solved(&outcomes);
    assert!(
        missing.is_empty(),
        "not solved by the interior-point method: {missing:?}"
    );
}
