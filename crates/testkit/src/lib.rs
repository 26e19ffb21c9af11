//! Test support for the SDU crates: a global allocator that counts allocations per thread,
//! so a test can assert that a hot loop (an ODE right-hand side, a control tick, a SIL
//! step) allocates nothing. One place for the `unsafe impl` the check needs.
//!
//! In a test binary:
//!
//! ```ignore
//! #[global_allocator]
//! static GLOBAL: sdu_testkit::CountingAllocator = sdu_testkit::CountingAllocator;
//!
//! let before = sdu_testkit::allocations();
//! hot_loop();
//! assert_eq!(sdu_testkit::allocations() - before, 0);
//! ```
//!
//! Counting is per thread (tests run on parallel threads), so other tests do not disturb it.
//!
//! [`strings`] holds the input strategies of the grammar property tests.

// The one `unsafe impl GlobalAlloc` of the workspace's tests: it forwards to the system
// allocator unchanged.
#![allow(unsafe_code)]

pub mod strings;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// The system allocator, counting `alloc` calls of the calling thread.
pub struct CountingAllocator;

// SAFETY: forwards to the system allocator unchanged; only counts calls in a
// const-initialised thread-local without destructor (no allocation, no re-entrancy).
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
}

/// Allocations made by this thread so far (counted only where [`CountingAllocator`] is the
/// global allocator; 0 otherwise).
pub fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}
