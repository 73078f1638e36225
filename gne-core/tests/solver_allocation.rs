//! The solver allocates per solve (the report), never per iteration: the
//! number of allocations of a solve does not depend on how many iterations
//! it takes. Counted with a global allocator that counts per thread (the
//! tests run in parallel).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use gne_core::mcp::{ClosureMcp, JacobianPattern};
use gne_core::solver::{Solver, SolverSettings};

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count_one() {
    // `try_with`: the thread-local may already be gone while a thread exits.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count_one();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count_one();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Tridiagonal NCP `F(z) = A z + z^3 - 1` on `z >= 0` (bounded above on
/// every third variable), with a sparse pattern.
fn tridiagonal_ncp(n: usize) -> (JacobianPattern, impl gne_core::mcp::Mcp) {
    let mut entries = Vec::new();
    for i in 0..n {
        entries.push((i, i));
        if i > 0 {
            entries.push((i, i - 1));
            entries.push((i - 1, i));
        }
    }
    let pattern = JacobianPattern::from_entries(n, &entries).unwrap();
    let p = pattern.clone();
    let upper: Vec<f64> = (0..n)
        .map(|i| if i % 3 == 0 { 0.4 } else { f64::INFINITY })
        .collect();
    let problem = ClosureMcp::new(
        vec![0.0; n],
        upper,
        pattern.clone(),
        move |z: &[f64], f: &mut [f64]| {
            for i in 0..n {
                let left = if i > 0 { z[i - 1] } else { 0.0 };
                let right = if i + 1 < n { z[i + 1] } else { 0.0 };
                f[i] = 3.0 * z[i] - left - right + z[i].powi(3) - 1.0 + 0.5 * (i % 7) as f64 - 1.5;
            }
        },
        move |z: &[f64], jac: &mut [f64]| {
            for (k, (r, c)) in p.entries().enumerate() {
                jac[k] = if r == c {
                    3.0 + 3.0 * z[r] * z[r]
                } else {
                    -1.0
                };
            }
        },
    )
    .unwrap();
    (pattern, problem)
}

#[test]
fn allocations_per_solve_do_not_grow_with_iterations() {
    let n = 200;
    let (pattern, mut problem) = tridiagonal_ncp(n);
    let mut solver = Solver::new(&pattern, without_restarts()).unwrap();
    let far = vec![5.0; n];
    let report = solver.solve(&mut problem, &far).unwrap();
    assert!(
        report.is_solved() && report.iterations >= 4,
        "{:?}",
        report.iterations
    );

    let count = |solver: &mut Solver, problem: &mut _, z0: &[f64], max_iterations: usize| {
        solver.settings_mut().max_iterations = max_iterations;
        let before = allocations();
        let report = solver.solve(problem, z0).unwrap();
        let used = allocations() - before;
        (used, report.iterations)
    };
    let (one, it_one) = count(&mut solver, &mut problem, &far, 1);
    let (all, it_all) = count(&mut solver, &mut problem, &far, 100);
    assert_eq!((it_one, it_all), (1, report.iterations));
    assert_eq!(
        one, all,
        "allocations: {one} for 1 iteration, {all} for {it_all}"
    );
}

#[test]
fn large_grid_allocations_do_not_grow_with_iterations() {
    // A 64 x 64 grid problem with dense factors; by default it still uses the
    // allocation-free refactorization (faer's supernodal LU, which allocates,
    // is opt-in with `supernodal_lu`).
    let m = 64;
    let n = m * m;
    let mut entries = Vec::new();
    for k in 0..n {
        entries.push((k, k));
        if k % m > 0 {
            entries.push((k, k - 1));
            entries.push((k - 1, k));
        }
        if k >= m {
            entries.push((k, k - m));
            entries.push((k - m, k));
        }
    }
    let pattern = JacobianPattern::from_entries(n, &entries).unwrap();
    let p = pattern.clone();
    let p2 = pattern.clone();
    let mut problem = ClosureMcp::new(
        vec![-1.0; n],
        vec![f64::INFINITY; n],
        pattern.clone(),
        move |z: &[f64], f: &mut [f64]| {
            f.fill(0.05);
            for (r, c) in p.entries() {
                f[r] += if r == c {
                    4.0 + z[c] * z[c] / 3.0
                } else {
                    -1.0
                } * z[c];
            }
        },
        move |z: &[f64], jac: &mut [f64]| {
            for (k, (r, c)) in p2.entries().enumerate() {
                jac[k] = if r == c { 4.0 + z[c] * z[c] } else { -1.0 };
            }
        },
    )
    .unwrap();
    let mut solver = Solver::new(&pattern, without_restarts()).unwrap();
    let z0 = vec![0.0; n];
    let report = solver.solve(&mut problem, &z0).unwrap();
    assert!(
        report.is_solved() && report.iterations >= 3,
        "{:?}",
        report.status
    );
    assert!(
        report.pivoted_factorizations < report.factorizations,
        "pivots are reused"
    );
    let mut count = |max_iterations: usize| {
        solver.settings_mut().max_iterations = max_iterations;
        let before = allocations();
        let r = solver.solve(&mut problem, &z0).unwrap();
        (allocations() - before, r.iterations)
    };
    let (one, _) = count(1);
    let (all, iterations) = count(100);
    assert_eq!(iterations, report.iterations);
    assert_eq!(
        one, all,
        "allocations: {one} for 1 iteration, {all} for {iterations}"
    );
}

/// A clone of a solver that has not solved yet (as a game's compiled
/// template is copied for every controller) keeps the memory the original
/// reserved: its first solve allocates exactly as the original's does,
/// instead of growing its vectors inside the solve.
#[test]
fn a_clone_allocates_no_more_than_its_original() {
    let n = 200;
    let (pattern, mut problem) = tridiagonal_ncp(n);
    let original = Solver::new(&pattern, without_restarts()).unwrap();
    let z0 = vec![5.0; n];
    let first_solve = |mut solver: Solver, problem: &mut dyn gne_core::mcp::Mcp| {
        let before = allocations();
        let report = solver.solve(problem, &z0).unwrap();
        assert!(report.is_solved() && report.pivoted_factorizations > 0);
        (allocations() - before, report.iterations)
    };
    let clone = original.clone();
    let (by_clone, it_clone) = first_solve(clone, &mut problem);
    let (by_original, it_original) = first_solve(original, &mut problem);
    assert_eq!(it_clone, it_original);
    assert_eq!(
        by_clone, by_original,
        "first solve: {by_clone} allocations by the clone, {by_original} by the original"
    );
}

/// Default settings without restarts, which would turn a 1-iteration limit
/// into several attempts.
fn without_restarts() -> SolverSettings {
    SolverSettings {
        restarts: Vec::new(),
        ..Default::default()
    }
}
