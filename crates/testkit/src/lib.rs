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
//! It also keeps the thread's live heap bytes and their peak ([`peak_bytes`] since
//! [`reset_peak`]), so a test can bound the memory a reader takes (`sdu-record`'s
//! streaming replay); memory that a C library allocates with its own `malloc` is not seen.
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
    /// Bytes allocated and not yet freed by this thread (negative when it frees what
    /// another thread allocated).
    static LIVE: Cell<isize> = const { Cell::new(0) };
    /// The most `LIVE` reached since the last [`reset_peak`].
    static PEAK: Cell<isize> = const { Cell::new(0) };
}

fn live_change(bytes: isize) {
    let _ = LIVE.try_with(|l| {
        let now = l.get().wrapping_add(bytes);
        l.set(now);
        let _ = PEAK.try_with(|p| p.set(p.get().max(now)));
    });
}

/// The system allocator, counting `alloc` calls of the calling thread.
pub struct CountingAllocator;

// SAFETY: forwards to the system allocator unchanged; only counts calls in a
// const-initialised thread-local without destructor (no allocation, no re-entrancy).
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            live_change(layout.size().cast_signed());
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        live_change(-layout.size().cast_signed());
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
}

/// Allocations made by this thread so far (counted only where [`CountingAllocator`] is the
/// global allocator; 0 otherwise).
pub fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

/// Heap bytes this thread has allocated and not freed (counted as [`allocations`] is).
pub fn live_bytes() -> isize {
    LIVE.with(Cell::get)
}

/// The most [`live_bytes`] reached since the last [`reset_peak`] (or the thread's start).
pub fn peak_bytes() -> isize {
    PEAK.with(Cell::get)
}

/// Start a new peak at the live bytes now.
pub fn reset_peak() {
    PEAK.with(|p| p.set(live_bytes()));
}
