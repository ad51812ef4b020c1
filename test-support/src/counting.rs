//! An allocator that counts allocations (`alloc` and `realloc`) while [`counted`] runs, for the
//! no-allocation tests. A test binary installs it with [`counting_allocator!`](crate::counting_allocator). It counts every
//! thread, so these binaries run without libtest (`harness = false` in their Cargo.toml) and
//! with [`run_tests`]: libtest's main thread allocates while it waits for a test.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// The system allocator, counting calls to `alloc` and `realloc` while counting is on ([`counted`]).
pub struct Counting;

static COUNT: AtomicUsize = AtomicUsize::new(0);
static ON: AtomicBool = AtomicBool::new(false);

// SAFETY: forwards to the system allocator, only counting calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        if ON.load(Ordering::Relaxed) {
            COUNT.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        if ON.load(Ordering::Relaxed) {
            COUNT.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(p, l, n) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(p, l) }
    }
}

/// Installs [`Counting`] as the binary's global allocator (once, in the test binary's root).
#[macro_export]
macro_rules! counting_allocator {
    () => {
        #[global_allocator]
        static COUNTING_ALLOCATOR: $crate::counting::Counting = $crate::counting::Counting;
    };
}

/// Runs `f` and returns its result with the allocations made meanwhile, on any thread.
pub fn counted<T>(f: impl FnOnce() -> T) -> (T, usize) {
    COUNT.store(0, Ordering::SeqCst);
    ON.store(true, Ordering::SeqCst);
    let r = f();
    ON.store(false, Ordering::SeqCst);
    (r, COUNT.load(Ordering::SeqCst))
}

/// Panics unless the counting allocator is this binary's allocator and counts.
pub fn assert_counting() {
    let (v, n) = counted(|| std::hint::black_box(Vec::<u8>::with_capacity(8)));
    drop(v);
    assert_eq!(n, 1, "the counting allocator is in use");
}

/// Runs the binary's tests the way libtest's command line asks, so that `cargo test NAME`,
/// `--exact`, `--list` and `--ignored` (cargo-nextest lists with `--list --format terse`) work
/// without libtest: a test runs when it matches one of the filters given, if any (a substring,
/// or the whole name with `--exact`), and no `--skip`; `--ignored` runs none (these tests are
/// never ignored); other flags are accepted and ignored. A failing test panics, which fails the
/// binary.
pub fn run_tests(tests: &[(&str, fn())]) {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let flag = |f: &str| args.iter().any(|a| a == f);
    // the values of libtest's options that take one are not filters
    let takes_value = ["--format", "--test-threads", "--skip", "--color", "--logfile", "-Z", "--shuffle-seed"];
    let mut filters = Vec::new();
    let mut skip = Vec::new();
    let mut i = 0;
    while i < args.len() {
        let a = &args[i];
        if a == "--skip" {
            skip.extend(args.get(i + 1).cloned());
            i += 2;
            continue;
        }
        if takes_value.contains(&a.as_str()) {
            i += 2;
            continue;
        }
        if !a.starts_with('-') {
            filters.push(a.clone());
        }
        i += 1;
    }
    let matches = |name: &str, f: &str| if flag("--exact") { name == f } else { name.contains(f) };
    let selected: Vec<&(&str, fn())> = tests
        .iter()
        .filter(|(name, _)| (filters.is_empty() || filters.iter().any(|f| matches(name, f))) && !skip.iter().any(|s| matches(name, s)) && !flag("--ignored"))
        .collect();
    if flag("--list") {
        for (name, _) in &selected {
            println!("{name}: test");
        }
        return;
    }
    for (name, test) in &selected {
        test();
        println!("test {name} ... ok");
    }
    println!("test result: ok. {} passed; 0 failed; 0 ignored; 0 measured; {} filtered out", selected.len(), tests.len() - selected.len());
}
