//! The counter counts: an allocation on this thread raises it, one on another thread does
//! not, and code that does not allocate leaves it alone (so a "0 allocations" assertion
//! elsewhere means something).

#[global_allocator]
static GLOBAL: sdu_testkit::CountingAllocator = sdu_testkit::CountingAllocator;

#[test]
fn counts_this_threads_allocations_only() {
    let before = sdu_testkit::allocations();
    let v: Vec<u64> = Vec::with_capacity(16);
    assert_eq!(sdu_testkit::allocations() - before, 1);
    drop(v);
    let mid = sdu_testkit::allocations();
    let handle = std::thread::spawn(|| vec![1u8; 64].len());
    let n = handle.join().expect("thread");
    assert_eq!(n, 64);
    // Spawning and joining may allocate on this thread; the vector of the other does not.
    let spawned = sdu_testkit::allocations() - mid;
    let mut x = 0u64;
    for i in 0..1000u64 {
        x = x.wrapping_add(i * i);
    }
    std::hint::black_box(x);
    assert_eq!(
        sdu_testkit::allocations() - mid,
        spawned,
        "arithmetic allocates nothing"
    );
}
