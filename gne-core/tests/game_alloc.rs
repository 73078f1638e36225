//! KKT evaluation allocates nothing: counted by a wrapping global allocator
//! (per thread, so the test harness does not interfere).

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use common::*;
use gne_core::game::{Game, GameSolver, KktSystem, SharedWeights, Start};
use gne_core::mcp::Mcp;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

#[test]
fn residual_and_jacobian_do_not_allocate() {
    let game = Zoo { p: 0.3 };
    let structure = game.structure().unwrap();
    let weights = SharedWeights::normalized(&structure);
    let x_fixed = vec![0.2; 7];
    for active in [vec![0, 1, 2], vec![1]] {
        let mut kkt = KktSystem::new(&game, &structure, &weights, &active, &x_fixed).unwrap();
        let z = vec![0.4; kkt.dim()];
        let mut f = vec![0.0; kkt.dim()];
        let mut jac = vec![0.0; kkt.pattern().nnz()];
        let before = allocations();
        for _ in 0..10 {
            kkt.residual(&z, &mut f);
            kkt.residual_and_jacobian(&z, &mut f, &mut jac);
        }
        assert_eq!(allocations() - before, 0, "active {active:?}");
        // The counter works: a Vec allocates.
        let v: Vec<u8> = Vec::with_capacity(3);
        assert!(allocations() > before && v.capacity() >= 3);
    }
}

/// A compiled game solver cloned before it solves (as a controller template
/// is copied for every race) solves with exactly the allocations of the
/// original: the clone keeps the memory its solver and evaluation buffers
/// reserved, instead of growing them inside its first solve.
#[test]
fn a_cloned_game_solver_allocates_as_the_original() {
    let mut original = GameSolver::new(ThreeCars::default());
    let weights = SharedWeights::normalized(original.structure().unwrap());
    let clone = original.clone();
    let solve = |solver: &mut GameSolver<ThreeCars>| {
        let before = allocations();
        let eq = solver.solve(&weights, Start::Cold).unwrap();
        assert!(eq.is_solved());
        (allocations() - before, eq.report.iterations)
    };
    let mut clone = clone;
    let by_clone = solve(&mut clone);
    let by_original = solve(&mut original);
    assert_eq!(
        by_clone, by_original,
        "(allocations, iterations): clone, original"
    );
}
