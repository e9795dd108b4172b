//! Fixed-size bit sets over the points of `V_n` (one bit per candidate tendon), ordered so that
//! comparing two sets of equal size lexicographically (as ascending sequences of point indices)
//! is one XOR and a lowest-bit test.

use std::cmp::Ordering;

/// A set of point indices `< 64·W`.
pub type Bits<const W: usize> = [u64; W];

/// `set ∪ {v}`.
#[inline]
pub fn with<const W: usize>(mut set: Bits<W>, v: usize) -> Bits<W> {
    set[v >> 6] |= 1u64 << (v & 63);
    set
}

/// Lexicographic comparison of two sets of equal size as ascending index sequences: the smaller
/// set holds the smallest element of the symmetric difference.
#[inline]
pub fn cmp_lex<const W: usize>(a: &Bits<W>, b: &Bits<W>) -> Ordering {
    for w in 0..W {
        let x = a[w] ^ b[w];
        if x != 0 {
            let low = x & x.wrapping_neg();
            return if a[w] & low != 0 {
                Ordering::Less
            } else {
                Ordering::Greater
            };
        }
    }
    Ordering::Equal
}

/// `acc |= other` over runtime-sized word slices (direction bit sets).
#[inline]
pub fn or_into(acc: &mut [u64], other: &[u64]) {
    for (a, b) in acc.iter_mut().zip(other) {
        *a |= b;
    }
}

/// True when `a ∪ b` contains every bit of `full`.
#[inline]
pub fn covers2(a: &[u64], b: &[u64], full: &[u64]) -> bool {
    a.iter()
        .zip(b)
        .zip(full)
        .all(|((x, y), f)| (x | y) & f == *f)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lex_order_matches_sorted_sequences() {
        let a = with(with([0u64; 2], 3), 70);
        let b = with(with([0u64; 2], 4), 5);
        assert_eq!(cmp_lex(&a, &b), Ordering::Less);
        assert_eq!(cmp_lex(&b, &a), Ordering::Greater);
        assert_eq!(cmp_lex(&a, &a), Ordering::Equal);
    }
}
