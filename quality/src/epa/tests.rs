use super::*;

/// Points of a fixed pseudo-random cloud (a linear congruential generator: no dependency).
fn cloud(n: usize, seed: u64, shift: f64) -> Vec<W6> {
    let mut s = seed;
    let mut next = || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    (0..n).map(|_| std::array::from_fn(|k| next() + if k == 0 { shift } else { 0.0 })).collect()
}

#[test]
fn robust_insertion_agrees_with_the_fast_one() {
    let mut e = Epa::default();
    for (seed, shift) in [(1, 0.0), (2, 0.3), (3, -0.5), (4, 2.0), (5, 0.1)] {
        let pts = cloud(80, seed, shift);
        let fast = e.run(&pts, &PointSet(&pts), Stop::Exact { rel: 1e-11 });
        assert!(!e.stats.robust);
        e.robust = true;
        let slow = e.run_once(&pts, &PointSet(&pts), Stop::Exact { rel: 1e-11 }).unwrap();
        assert!(e.stats.robust);
        assert!((fast - slow).abs() <= 1e-12 * fast.max(1e-300), "seed {seed}: {fast} vs {slow}");
        if shift.abs() < 1.0 {
            assert!(fast > 0.0, "seed {seed}");
        } else {
            assert_eq!(fast, 0.0);
        }
    }
}
