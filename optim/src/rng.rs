//! The random number generator and the two draws every operator uses.
//!
//! All randomness of an algorithm comes from one [`OptimRng`] (ChaCha8), drawn sequentially on
//! the calling thread; worker threads only evaluate. The draws below use only `next_u64`, so the
//! stream of an algorithm depends on the ChaCha core alone, not on `rand`'s distribution code.

use rand::RngCore;
use rand::SeedableRng;

/// The generator of every algorithm in this crate: serialisable (feature `serde` of
/// `rand_chacha`), so a checkpoint restores it exactly.
pub type OptimRng = rand_chacha::ChaCha8Rng;

/// A new generator from a 64-bit seed.
pub fn seeded(seed: u64) -> OptimRng {
    OptimRng::seed_from_u64(seed)
}

/// Uniform in `[0, 1)` with 53 random bits.
#[inline]
pub fn unit<R: RngCore + ?Sized>(rng: &mut R) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Uniform in `[lo, hi]` (`lo` when `lo == hi`).
#[inline]
pub fn uniform<R: RngCore + ?Sized>(rng: &mut R, lo: f64, hi: f64) -> f64 {
    let v = lo + unit(rng) * (hi - lo);
    v.clamp(lo, hi)
}

/// Uniform index in `0..n` (multiply-shift; bias below `n / 2^64`). `n` must be positive.
#[inline]
pub fn below<R: RngCore + ?Sized>(rng: &mut R, n: usize) -> usize {
    debug_assert!(n > 0);
    ((u128::from(rng.next_u64()) * n as u128) >> 64) as usize
}

/// A uniformly random permutation of `0..n` (Fisher-Yates).
pub fn permutation<R: RngCore + ?Sized>(rng: &mut R, n: usize) -> Vec<usize> {
    let mut p: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        let j = below(rng, i + 1);
        p.swap(i, j);
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_in_range() {
        let mut r = seeded(1);
        for _ in 0..10_000 {
            let u = unit(&mut r);
            assert!((0.0..1.0).contains(&u));
            assert!(below(&mut r, 7) < 7);
        }
        let mut p = permutation(&mut r, 50);
        p.sort_unstable();
        assert_eq!(p, (0..50).collect::<Vec<_>>());
    }
}
