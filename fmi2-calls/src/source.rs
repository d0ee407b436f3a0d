//! Where the call generator takes its decisions from: the fuzzer's bytes, or a seeded PRNG.

/// A stream of bytes that decides every call and argument.
pub trait ByteSource {
    /// The next byte; 0 once a finite source is used up.
    fn byte(&mut self) -> u8;

    /// Whether a finite source is used up (the call sequence then ends).
    fn is_exhausted(&self) -> bool;

    /// The next 4 bytes as a little-endian `u32`.
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.byte(), self.byte(), self.byte(), self.byte()])
    }

    /// The next 8 bytes as a little-endian `u64`.
    fn u64(&mut self) -> u64 {
        u64::from(self.u32()) | (u64::from(self.u32()) << 32)
    }

    /// A number in `0..n` (`n > 0`), from one byte when `n <= 256`.
    fn below(&mut self, n: usize) -> usize {
        debug_assert!(n > 0);
        if n <= 256 {
            usize::from(self.byte()) % n
        } else {
            self.u32() as usize % n
        }
    }

    /// True with probability about `numerator / 256`.
    fn chance(&mut self, numerator: u8) -> bool {
        self.byte() < numerator
    }

    /// A float uniform in `[lo, hi)`.
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let unit = (self.u32() as f64) / (u32::MAX as f64 + 1.0);
        lo + (hi - lo) * unit
    }
}

/// The fuzzer's input, read front to back.
#[derive(Debug)]
pub struct FuzzBytes<'a> {
    data: &'a [u8],
    at: usize,
}

impl<'a> FuzzBytes<'a> {
    /// A source over `data`.
    pub fn new(data: &'a [u8]) -> Self {
        FuzzBytes { data, at: 0 }
    }
}

impl ByteSource for FuzzBytes<'_> {
    fn byte(&mut self) -> u8 {
        let b = self.data.get(self.at).copied().unwrap_or(0);
        self.at = self.at.saturating_add(1);
        b
    }

    fn is_exhausted(&self) -> bool {
        self.at >= self.data.len()
    }
}

/// An endless, reproducible source: SplitMix64 from a seed.
#[derive(Clone, Debug)]
pub struct SeededBytes {
    state: u64,
    word: u64,
    left: u8,
}

impl SeededBytes {
    /// A source that gives the same bytes for the same seed on every machine.
    pub fn new(seed: u64) -> Self {
        SeededBytes {
            state: seed,
            word: 0,
            left: 0,
        }
    }

    fn next_word(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
}

impl ByteSource for SeededBytes {
    fn byte(&mut self) -> u8 {
        if self.left == 0 {
            self.word = self.next_word();
            self.left = 8;
        }
        let b = self.word as u8;
        self.word >>= 8;
        self.left -= 1;
        b
    }

    fn is_exhausted(&self) -> bool {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fuzz_bytes_end_with_zeros() {
        let mut s = FuzzBytes::new(&[7, 9]);
        assert_eq!((s.byte(), s.is_exhausted()), (7, false));
        assert_eq!((s.byte(), s.is_exhausted()), (9, true));
        assert_eq!(s.byte(), 0);
    }

    #[test]
    fn seeded_bytes_are_reproducible() {
        let a: Vec<u8> = (0..40)
            .map({
                let mut s = SeededBytes::new(42);
                move |_| s.byte()
            })
            .collect();
        let mut s = SeededBytes::new(42);
        assert!(a.iter().all(|&b| b == s.byte()));
        assert_ne!(SeededBytes::new(43).byte(), SeededBytes::new(42).byte());
    }
}
