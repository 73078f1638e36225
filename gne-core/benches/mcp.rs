//! Solver benchmarks: a nonlinear obstacle problem on 2-D grids (n = 100,
//! 1 000, 10 000), a 1-D obstacle LCP (n = 1e3 .. 1e5) for the growth of
//! the iteration counts with the mesh, and an MCP shaped like the racing
//! game's KKT system (290 rows, about 1 700 nonzeros, block-banded).
//!
//! `cargo bench -p gne-core --bench mcp`

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use gne_core::mcp::{JacobianPattern, Mcp};
use gne_core::solver::{Method, Solver, SolverSettings};

/// Membrane pushed down onto an obstacle, with a cubic stiffening term:
/// `F(z) = L z / h^2 + z^3 - f` on an `nx x ny` grid (zero Dirichlet
/// boundary), `psi <= z`, and also `z <= 1` on every other node (inactive
/// upper bounds, so both bound types occur).
struct Obstacle {
    nx: usize,
    ny: usize,
    inv_h2: f64,
    force: f64,
    lower: Vec<f64>,
    upper: Vec<f64>,
    pattern: JacobianPattern,
    diagonal: Vec<usize>,
}

impl Obstacle {
    fn new(nx: usize, ny: usize) -> Self {
        let n = nx * ny;
        let h = 1.0 / (nx.max(ny) + 1) as f64;
        let idx = |i: usize, j: usize| i + nx * j;
        let mut entries = Vec::with_capacity(5 * n);
        let mut lower = vec![0.0; n];
        let mut upper = vec![f64::INFINITY; n];
        for j in 0..ny {
            for i in 0..nx {
                let k = idx(i, j);
                entries.push((k, k));
                if i > 0 {
                    entries.push((k, idx(i - 1, j)));
                }
                if i + 1 < nx {
                    entries.push((k, idx(i + 1, j)));
                }
                if j > 0 {
                    entries.push((k, idx(i, j - 1)));
                }
                if j + 1 < ny {
                    entries.push((k, idx(i, j + 1)));
                }
                let (x, y) = (
                    (i + 1) as f64 / (nx + 1) as f64,
                    (j + 1) as f64 / (ny + 1) as f64,
                );
                lower[k] = -0.05 - 2.0 * ((x - 0.5).powi(2) + (y - 0.5).powi(2));
                if k % 2 == 0 {
                    upper[k] = 1.0;
                }
            }
        }
        let pattern = JacobianPattern::from_entries(n, &entries).unwrap();
        let diagonal = (0..n).map(|k| pattern.position(k, k).unwrap()).collect();
        Self {
            nx,
            ny,
            inv_h2: 1.0 / (h * h),
            force: -20.0,
            lower,
            upper,
            pattern,
            diagonal,
        }
    }

    fn eval(&self, z: &[f64], f: &mut [f64]) {
        let (nx, ny) = (self.nx, self.ny);
        for j in 0..ny {
            for i in 0..nx {
                let k = i + nx * j;
                let mut lap = 4.0 * z[k];
                if i > 0 {
                    lap -= z[k - 1];
                }
                if i + 1 < nx {
                    lap -= z[k + 1];
                }
                if j > 0 {
                    lap -= z[k - nx];
                }
                if j + 1 < ny {
                    lap -= z[k + nx];
                }
                f[k] = lap * self.inv_h2 + z[k].powi(3) - self.force;
            }
        }
    }
}

impl Mcp for Obstacle {
    fn dim(&self) -> usize {
        self.nx * self.ny
    }
    fn lower(&self) -> &[f64] {
        &self.lower
    }
    fn upper(&self) -> &[f64] {
        &self.upper
    }
    fn pattern(&self) -> &JacobianPattern {
        &self.pattern
    }
    fn residual(&mut self, z: &[f64], f: &mut [f64]) {
        self.eval(z, f)
    }
    fn residual_and_jacobian(&mut self, z: &[f64], f: &mut [f64], jac: &mut [f64]) {
        self.eval(z, f);
        // Off-diagonal entries are -1/h^2, the diagonal 4/h^2 + 3 z^2.
        jac.fill(-self.inv_h2);
        for (k, &d) in self.diagonal.iter().enumerate() {
            jac[d] = 4.0 * self.inv_h2 + 3.0 * z[k] * z[k];
        }
    }
}

/// The 1-D obstacle LCP in finite-element scaling: `F = K z / h + h f`,
/// `K = tridiag(-1, 2, -1)`, `f = 10 + 20 x`, obstacle
/// `l = -0.3 + (x - 0.5)^2` below, a ceiling `0.5` on every third node.
struct Obstacle1d {
    h: f64,
    lower: Vec<f64>,
    upper: Vec<f64>,
    pattern: JacobianPattern,
}

impl Obstacle1d {
    fn new(n: usize) -> Self {
        let h = 1.0 / (n + 1) as f64;
        let lower = (0..n)
            .map(|i| -0.3 + ((i + 1) as f64 * h - 0.5).powi(2))
            .collect();
        let upper = (0..n)
            .map(|i| if i % 3 == 0 { 0.5 } else { f64::INFINITY })
            .collect();
        let mut entries = Vec::with_capacity(3 * n);
        for j in 0..n {
            entries.push((j, j));
            if j > 0 {
                entries.extend([(j - 1, j), (j, j - 1)]);
            }
        }
        let pattern = JacobianPattern::from_entries(n, &entries).unwrap();
        Self {
            h,
            lower,
            upper,
            pattern,
        }
    }
}

impl Mcp for Obstacle1d {
    fn dim(&self) -> usize {
        self.lower.len()
    }
    fn lower(&self) -> &[f64] {
        &self.lower
    }
    fn upper(&self) -> &[f64] {
        &self.upper
    }
    fn pattern(&self) -> &JacobianPattern {
        &self.pattern
    }
    fn residual(&mut self, z: &[f64], f: &mut [f64]) {
        let (n, h) = (z.len(), self.h);
        for i in 0..n {
            let left = if i > 0 { z[i - 1] } else { 0.0 };
            let right = if i + 1 < n { z[i + 1] } else { 0.0 };
            f[i] = (2.0 * z[i] - left - right) / h + h * (10.0 + 20.0 * (i + 1) as f64 * h);
        }
    }
    fn residual_and_jacobian(&mut self, z: &[f64], f: &mut [f64], jac: &mut [f64]) {
        self.residual(z, f);
        let (ptr, rows) = (self.pattern.col_ptrs(), self.pattern.row_indices());
        for j in 0..z.len() {
            for k in ptr[j]..ptr[j + 1] {
                jac[k] = if rows[k] == j { 2.0 } else { -1.0 } / self.h;
            }
        }
    }
}

/// An MCP with the structure of a two-player dynamic game's KKT system
/// (horizon `N`, by default 10; 6 states, 2 inputs per player and stage, one shared
/// inequality per stage): per player and stage the stationarity rows of the
/// states (dense 6x6 Hessian block, dynamics multipliers, the shared
/// constraint's gradient and a coupling to the other player's position) and
/// of the inputs (box bounds), the dynamics rows (free multipliers), and the
/// shared constraint rows (`sigma >= 0`).
///
/// `F(z) = K z + c .* z^3 + q` with `K` = positive definite Hessian blocks
/// plus a skew constraint coupling, so the problem is monotone and solvable;
/// the cubic terms act on the primal variables only.
struct RacingShaped {
    n: usize,
    lower: Vec<f64>,
    upper: Vec<f64>,
    pattern: JacobianPattern,
    values: Vec<f64>,
    cubic: Vec<f64>,
    q: Vec<f64>,
    diagonal: Vec<usize>,
}

impl RacingShaped {
    /// The instance with horizon `horizon` (stages).
    fn new(horizon: usize) -> Self {
        const PLAYERS: usize = 2;
        let stages = horizon;
        const NX: usize = 6;
        const NU: usize = 2;
        let per_stage = NX + NU + NX;
        let n = PLAYERS * stages * per_stage + stages;
        let x = |p: usize, k: usize, a: usize| (p * stages + k) * per_stage + a;
        let u = |p: usize, k: usize, a: usize| (p * stages + k) * per_stage + NX + a;
        let lam = |p: usize, k: usize, a: usize| (p * stages + k) * per_stage + NX + NU + a;
        let sigma = |k: usize| PLAYERS * stages * per_stage + k;
        // Deterministic pseudo-random values in [-1, 1].
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut rnd = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut triplets: Vec<(usize, usize, f64)> = Vec::new();
        let skew = |t: &mut Vec<(usize, usize, f64)>, r: usize, c: usize, v: f64| {
            t.push((r, c, v));
            t.push((c, r, -v));
        };
        let mut lower = vec![f64::NEG_INFINITY; n];
        let mut upper = vec![f64::INFINITY; n];
        for p in 0..PLAYERS {
            for k in 0..stages {
                // Hessian of the state cost: a dense 6x6 positive definite block.
                for a in 0..NX {
                    for b in 0..NX {
                        let v = if a == b {
                            4.0
                        } else if (a + b) % 3 == 0 {
                            0.3 * rnd()
                        } else {
                            continue;
                        };
                        triplets.push((x(p, k, a), x(p, k, b), v));
                    }
                    triplets.push((
                        u(p, k, a % NU),
                        u(p, k, a % NU),
                        if a < NU { 1.0 } else { 0.0 },
                    ));
                }
                // Dynamics: x_{k+1} = A x_k + B u_k, multiplier lam_k (x_0 is a parameter).
                for a in 0..NX {
                    skew(&mut triplets, x(p, k, a), lam(p, k, a), 1.0);
                    if k > 0 {
                        for b in 0..NX {
                            if a == b || (a + 2 * b) % 4 == 1 {
                                let v = if a == b { -1.0 } else { -0.1 * rnd() };
                                skew(&mut triplets, x(p, k - 1, b), lam(p, k, a), v);
                            }
                        }
                    }
                    // Input u_k drives x_{k+1} (this stage's states).
                    for b in 0..NU {
                        if (a + b) % 2 == 0 || a >= 4 {
                            skew(
                                &mut triplets,
                                u(p, k, b),
                                lam(p, k, a),
                                -0.1 * (1.0 + rnd().abs()),
                            );
                        }
                    }
                }
                // Shared collision constraint through positions X, Y (states 4, 5).
                for a in 4..NX {
                    skew(&mut triplets, x(p, k, a), sigma(k), 0.5 * rnd());
                    // The other player's position enters this player's rows.
                    triplets.push((x(p, k, a), x(1 - p, k, a), 0.2 * rnd()));
                }
                // Bounds: speed, lateral offset, inputs.
                (lower[x(p, k, 0)], upper[x(p, k, 0)]) = (0.0, 3.0);
                (lower[x(p, k, 3)], upper[x(p, k, 3)]) = (-0.5, 0.5);
                (lower[u(p, k, 0)], upper[u(p, k, 0)]) = (-2.1, 2.1);
                (lower[u(p, k, 1)], upper[u(p, k, 1)]) = (-0.436, 0.436);
            }
        }
        for k in 0..stages {
            lower[sigma(k)] = 0.0;
        }
        triplets.retain(|t| t.2 != 0.0);
        let pairs: Vec<(usize, usize)> = triplets.iter().map(|t| (t.0, t.1)).collect();
        let pattern = JacobianPattern::from_entries_merged(n, &pairs).unwrap();
        let mut values = vec![0.0; pattern.nnz()];
        for &(r, c, v) in &triplets {
            values[pattern.position(r, c).unwrap()] += v;
        }
        let mut cubic = vec![0.0; n];
        let mut q = vec![0.0; n];
        for i in 0..n {
            let primal = i < PLAYERS * stages * per_stage && (i % per_stage) < NX + NU;
            if primal && pattern.position(i, i).is_some() {
                cubic[i] = 0.5 * (1.0 + rnd());
            }
            // Small offsets in the dynamics keep the bounded states feasible.
            q[i] = if primal { 2.0 * rnd() } else { 0.05 * rnd() };
        }
        let diagonal = (0..n)
            .map(|i| pattern.position(i, i).unwrap_or(usize::MAX))
            .collect();
        Self {
            n,
            lower,
            upper,
            pattern,
            values,
            cubic,
            q,
            diagonal,
        }
    }
}

impl Mcp for RacingShaped {
    fn dim(&self) -> usize {
        self.n
    }
    fn lower(&self) -> &[f64] {
        &self.lower
    }
    fn upper(&self) -> &[f64] {
        &self.upper
    }
    fn pattern(&self) -> &JacobianPattern {
        &self.pattern
    }
    fn residual(&mut self, z: &[f64], f: &mut [f64]) {
        for i in 0..self.n {
            f[i] = self.q[i] + self.cubic[i] * z[i].powi(3);
        }
        let (cp, rows) = (self.pattern.col_ptrs(), self.pattern.row_indices());
        for j in 0..self.n {
            for k in cp[j]..cp[j + 1] {
                f[rows[k]] += self.values[k] * z[j];
            }
        }
    }
    fn residual_and_jacobian(&mut self, z: &[f64], f: &mut [f64], jac: &mut [f64]) {
        self.residual(z, f);
        jac.copy_from_slice(&self.values);
        for (i, &d) in self.diagonal.iter().enumerate() {
            if d != usize::MAX {
                jac[d] += 3.0 * self.cubic[i] * z[i] * z[i];
            }
        }
    }
}

fn solve_once<P: Mcp>(solver: &mut Solver, problem: &mut P, z0: &[f64]) -> usize {
    let report = solver.solve(problem, z0).unwrap();
    report.iterations
}

fn obstacle(c: &mut Criterion) {
    let mut group = c.benchmark_group("obstacle");
    for (nx, ny) in [(10, 10), (25, 40), (100, 100)] {
        let mut problem = Obstacle::new(nx, ny);
        let n = problem.dim();
        let z0 = vec![0.0; n];
        let mut solver = Solver::new(problem.pattern(), SolverSettings::default()).unwrap();
        let report = solver.solve(&mut problem, &z0).unwrap();
        assert!(report.is_solved(), "obstacle {n}: {:?}", report.status);
        let active = report
            .z
            .iter()
            .zip(&problem.lower)
            .filter(|(z, l)| (*z - *l).abs() < 1e-9)
            .count();
        eprintln!(
            "obstacle n = {n}: nnz(J) = {}, {} iterations, {} residual / {} Jacobian evaluations, {active} active bounds",
            problem.pattern().nnz(),
            report.iterations,
            report.residual_evaluations,
            report.jacobian_evaluations
        );
        if n >= 10_000 {
            group.sample_size(10);
        }
        group.bench_function(BenchmarkId::new("solve", n), |b| {
            b.iter(|| black_box(solve_once(&mut solver, &mut problem, &z0)))
        });
        if n >= 10_000 {
            let settings = SolverSettings {
                supernodal_lu: true,
                ..Default::default()
            };
            let mut supernodal = Solver::new(problem.pattern(), settings).unwrap();
            group.bench_function(BenchmarkId::new("solve_supernodal_lu", n), |b| {
                b.iter(|| black_box(solve_once(&mut supernodal, &mut problem, &z0)))
            });
        }
        let mut one_step = Solver::new(
            problem.pattern(),
            SolverSettings {
                max_iterations: 1,
                ..Default::default()
            },
        )
        .unwrap();
        group.bench_function(BenchmarkId::new("one_iteration", n), |b| {
            b.iter(|| black_box(solve_once(&mut one_step, &mut problem, &z0)))
        });
        group.bench_function(BenchmarkId::new("symbolic_analysis", n), |b| {
            b.iter(|| black_box(Solver::new(problem.pattern(), SolverSettings::default()).unwrap()))
        });
    }
    group.finish();
}

/// Interior-point against semismooth Newton (without row scaling, its
/// better setting here) on the 1-D obstacle LCP: iteration counts and
/// solve times as the mesh is refined.
fn obstacle_1d(c: &mut Criterion) {
    let mut group = c.benchmark_group("obstacle_1d");
    group.sample_size(10);
    for n in [1_000, 10_000, 100_000] {
        let mut problem = Obstacle1d::new(n);
        let z0 = vec![0.0; n];
        for (name, settings) in [
            (
                "interior_point",
                SolverSettings {
                    method: Method::InteriorPoint,
                    ..Default::default()
                },
            ),
            (
                "semismooth_unscaled",
                SolverSettings {
                    row_scaling_floor: None,
                    max_iterations: 400,
                    ..Default::default()
                },
            ),
        ] {
            let mut solver = Solver::new(problem.pattern(), settings).unwrap();
            let report = solver.solve(&mut problem, &z0).unwrap();
            assert!(
                report.is_solved(),
                "obstacle_1d {n} {name}: {:?}",
                report.status
            );
            eprintln!(
                "obstacle_1d n = {n}, {name}: {} iterations, {} factorizations",
                report.iterations, report.factorizations
            );
            group.bench_function(BenchmarkId::new(name, n), |b| {
                b.iter(|| black_box(solve_once(&mut solver, &mut problem, &z0)))
            });
        }
    }
    group.finish();
}

fn racing_shaped(c: &mut Criterion) {
    let mut group = c.benchmark_group("racing_shaped");
    let mut problem = RacingShaped::new(10);
    let n = problem.dim();
    let z0 = vec![0.0; n];
    let mut solver = Solver::new(problem.pattern(), SolverSettings::default()).unwrap();
    let report = solver.solve(&mut problem, &z0).unwrap();
    assert!(report.is_solved(), "racing-shaped: {:?}", report.status);
    eprintln!(
        "racing-shaped n = {n}: nnz(J) = {}, nnz(H) = {}, {} iterations, {} residual / {} Jacobian evaluations",
        problem.pattern().nnz(),
        solver.newton_matrix_nnz(),
        report.iterations,
        report.residual_evaluations,
        report.jacobian_evaluations
    );
    group.bench_function("solve", |b| {
        b.iter(|| black_box(solve_once(&mut solver, &mut problem, &z0)))
    });
    let mut one_step = Solver::new(
        problem.pattern(),
        SolverSettings {
            max_iterations: 1,
            ..Default::default()
        },
    )
    .unwrap();
    group.bench_function("one_iteration", |b| {
        b.iter(|| black_box(solve_once(&mut one_step, &mut problem, &z0)))
    });
    let mut no_step = Solver::new(
        problem.pattern(),
        SolverSettings {
            max_iterations: 0,
            ..Default::default()
        },
    )
    .unwrap();
    group.bench_function("evaluation_only", |b| {
        b.iter(|| black_box(solve_once(&mut no_step, &mut problem, &z0)))
    });
    group.finish();
}

/// What a dense path for tiny problems would replace: one numeric LU and
/// solve of a dense `n x n` matrix, by faer's pivoting sparse LU (symbolic
/// analysis done once) and by nalgebra's dense LU; and the solver's own cost
/// per iteration on an LCP with that matrix (which reuses its pivots).
fn tiny_linear_algebra(c: &mut Criterion) {
    use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
    use faer::sparse::linalg::lu::{NumericLu, factorize_symbolic_lu};
    use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
    use faer::{Conj, MatMut, Par};

    let mut group = c.benchmark_group("tiny_linear_algebra");
    for n in [4usize, 8, 16, 32] {
        let value = |r: usize, c: usize| {
            if r == c {
                n as f64 + 1.0
            } else {
                ((r * 7 + c * 3) % 5) as f64 * 0.1 - 0.2
            }
        };
        let col_ptrs: Vec<usize> = (0..=n).map(|j| j * n).collect();
        let rows: Vec<usize> = (0..n * n).map(|k| k % n).collect();
        let values: Vec<f64> = (0..n * n).map(|k| value(k % n, k / n)).collect();
        let structure = SymbolicSparseColMat::new_checked(n, n, col_ptrs, None, rows);
        let symbolic = factorize_symbolic_lu(structure.as_ref(), Default::default()).unwrap();
        let mut numeric = NumericLu::new();
        let mut memory = MemBuffer::new(StackReq::any_of(&[
            symbolic.factorize_numeric_lu_scratch::<f64>(Par::Seq, Default::default()),
            symbolic.solve_in_place_scratch::<f64>(1, Par::Seq),
        ]));
        let mut rhs = vec![1.0; n];
        group.bench_function(BenchmarkId::new("faer_sparse_lu", n), |b| {
            b.iter(|| {
                let a = SparseColMatRef::new(structure.as_ref(), &values);
                let lu = symbolic
                    .factorize_numeric_lu(
                        &mut numeric,
                        a,
                        Par::Seq,
                        MemStack::new(&mut memory),
                        Default::default(),
                    )
                    .unwrap();
                rhs.fill(1.0);
                lu.solve_in_place_with_conj(
                    Conj::No,
                    MatMut::from_column_major_slice_mut(&mut rhs, n, 1),
                    Par::Seq,
                    MemStack::new(&mut memory),
                );
                black_box(rhs[0])
            })
        });
        let dense = nalgebra::DMatrix::from_fn(n, n, value);
        let mut x = nalgebra::DVector::from_element(n, 1.0);
        // nalgebra's LU consumes its matrix: the copy stands for assembling H.
        group.bench_function(BenchmarkId::new("nalgebra_dense_lu", n), |b| {
            b.iter(|| {
                let lu = dense.clone().lu();
                x.fill(1.0);
                lu.solve_mut(&mut x);
                black_box(x[0])
            })
        });
        // The whole solver on an LCP with this matrix: one iteration, and the
        // evaluation-only baseline (max_iterations = 0), so that the LU's
        // share of an iteration can be compared with the dense LU above.
        let q: Vec<f64> = (0..n)
            .map(|i| if i % 2 == 0 { -1.0 } else { 0.5 })
            .collect();
        let m = dense.clone();
        let m2 = dense.clone();
        let mut lcp = gne_core::mcp::ClosureMcp::new(
            vec![0.0; n],
            vec![f64::INFINITY; n],
            JacobianPattern::dense(n),
            move |z: &[f64], f: &mut [f64]| {
                f.copy_from_slice(&q);
                for j in 0..n {
                    for i in 0..n {
                        f[i] += m[(i, j)] * z[j];
                    }
                }
            },
            move |_z: &[f64], jac: &mut [f64]| jac.copy_from_slice(m2.as_slice()),
        )
        .unwrap();
        let z0 = vec![1.0; n];
        for (name, max_iterations) in [("solver_one_iteration", 1), ("solver_evaluation_only", 0)] {
            let settings = SolverSettings {
                max_iterations,
                ..Default::default()
            };
            let mut solver = Solver::new(&JacobianPattern::dense(n), settings).unwrap();
            group.bench_function(BenchmarkId::new(name, n), |b| {
                b.iter(|| black_box(solve_once(&mut solver, &mut lcp, &z0)))
            });
        }
    }
    group.finish();
}

/// One factorization and solve of the Newton matrix (through the
/// `bench_hook`), on the matrices of a cold solve of the racing-shaped MCP
/// at horizons 10 to 80, cycling through the solve's iterates so that
/// rejected pivot sequences are counted as often as the solve meets them.
fn newton_lu(c: &mut Criterion) {
    use gne_core::solver::bench_hook::{NewtonBench, Recorder};
    use std::time::{Duration, Instant};

    let mut group = c.benchmark_group("newton_lu");
    for horizon in [10, 20, 40, 80] {
        let mut problem = RacingShaped::new(horizon);
        let n = problem.dim();
        let z0 = vec![0.0; n];
        let pattern = problem.pattern().clone();
        let mut solver = Solver::new(&pattern, SolverSettings::default()).unwrap();
        let mut recorder = Recorder {
            inner: &mut problem,
            points: Vec::new(),
        };
        // The synthetic instance need not be solvable at every horizon (at
        // N = 80 it hits the iteration limit); its iterates still give
        // Newton matrices of the right shape.
        solver.solve(&mut recorder, &z0).unwrap();
        let mut points = recorder.points;
        points.truncate(40);
        let mut bench = NewtonBench::new(&pattern, None, problem.lower(), problem.upper()).unwrap();
        bench.scale_rows(&points[0].2);
        let mut rhs = vec![0.0; n];
        let run = |bench: &mut NewtonBench, k: usize, rhs: &mut [f64]| -> (Duration, bool) {
            let (z, f, jac) = &points[k % points.len()];
            bench.assemble(z, f, jac, 0.0);
            for (x, &fi) in rhs.iter_mut().zip(f) {
                *x = -fi;
            }
            let start = Instant::now();
            let reused = bench.factor_and_solve(rhs).expect("nonsingular");
            (start.elapsed(), reused)
        };
        let reused = (0..4 * points.len())
            .filter(|&k| run(&mut bench, k, &mut rhs).1)
            .count();
        eprintln!(
            "newton_lu N = {horizon}: n = {n}, nnz(J) = {}, {} iterates, factor nnz = {}, multiply-adds = {}, reused pivots {reused} of {}",
            pattern.nnz(),
            points.len(),
            bench.factor_nnz(),
            bench.multiply_adds(),
            4 * points.len(),
        );
        group.bench_function(BenchmarkId::new("factor_and_solve", horizon), |b| {
            let mut k = 0;
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    total += run(&mut bench, k, &mut rhs).0;
                    k += 1;
                }
                total
            })
        });
    }
    group.finish();
}

criterion_group!(
    benches,
    obstacle,
    obstacle_1d,
    racing_shaped,
    tiny_linear_algebra,
    newton_lu
);
criterion_main!(benches);
