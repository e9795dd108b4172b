//! The fast path of [`Canonicalizer`](super::Canonicalizer) for at most [`SMALL_M`] = 8 tendons and
//! [`SMALL_N`] = 5 joints: fixed-size state on the stack and branch-free sorting networks.
//!
//! Method: the breadth-first search over flip prefixes of [`Canonicalizer`](super::Canonicalizer).
//! All flip prefixes that survive joint `k` give the same rows `1..k` of `C` (eq 30), hence the
//! same descending list of the tendons' `k`-digit prefix codes (base 3, eq 31, joint 1 most
//! significant). Row `k + 1` of a child (sign `σ` of joint `k + 1`) is read off the descending
//! sort of its children's codes `3·prefix + digit`; since the prefixes agree position by
//! position, comparing those sorted code lists lexicographically compares the rows `k + 1`. (Two
//! flips whose rows differ earlier must not be compared this way: the flip giving the largest
//! tendon code need not give the largest row 1, e.g. `[[1,-1],[-1,0],[-1,0]]`.) Here
//!
//! * the digits of every joint column are computed once, branch-free, one byte per tendon of a
//!   `u64`, unflipped and flipped;
//! * a survivor keeps its tendons' prefix codes in input order, one byte per tendon of a `u64`
//!   (codes stay below 3⁵, so `3·codes + digits` computes all children's codes at once without
//!   carries); only the comparison sorts them: lanes `code·8 + (7 − j)` for
//!   tendon `j` (so equal codes keep input order) go through an optimal sorting network and are
//!   packed into one `u128` with the index bits masked off, so comparing two rows is one integer
//!   comparison;
//! * the first two joints are compared without sorting, by counting (`counted_row`): their
//!   prefixes take at most 3 values, and the tendons of one value are found with a few word
//!   operations (joint 1 simply gets its majority sign made positive). From joint 3 on sorting is
//!   cheaper than counting over the 9 prefix values (bench `canonical`, `benches/README.md`);
//! * a joint column of zeros is never flipped (both signs give the same matrix);
//! * the sorted lanes of the winner at the last joint carry the tendon permutation.
//!
//! Ties: among flips giving the same canonical matrix the first found is kept (ordered by joint 1's
//! sign, unflipped first, then joint 2's, and so on); equal tendons stay in input order.

/// Largest m of the fast path (tendon indices take 3 bits of a lane).
pub(super) const SMALL_M: usize = 8;
/// Largest n of the fast path (codes below 3⁵ fit a byte).
pub(super) const SMALL_N: usize = 5;

/// Low bits of a lane holding `7 − j` for tendon `j`.
const INDEX_BITS: u32 = 3;
/// Per 16-bit lane of a packed sorted list: the code bits (index bits cleared).
const CODE_MASK: u128 = 0xfff8_fff8_fff8_fff8_fff8_fff8_fff8_fff8;
/// Most survivors of one level: one per flip prefix.
const MAX_SURVIVORS: usize = 1 << SMALL_N;

/// Sorting networks on `L` lanes, descending: the optimal ones with 5, 12 and 19 comparators for
/// 4, 6 and 8 lanes (Knuth, TAOCP 5.3.4), written out so that the lanes stay in registers.
trait Network<const L: usize> {
    fn sort(v: &mut [u16; L]);
}

/// Marker for the sorting networks.
struct Networks;

/// Compare-exchange of lanes `a < b` of `v`, larger first.
macro_rules! exchange {
    ($v:ident; $(($a:literal, $b:literal)),* $(,)?) => {
        $(
            let (x, y) = ($v[$a], $v[$b]);
            $v[$a] = x.max(y);
            $v[$b] = x.min(y);
        )*
    };
}

impl Network<4> for Networks {
    #[inline(always)]
    fn sort(v: &mut [u16; 4]) {
        exchange!(v; (0, 2), (1, 3), (0, 1), (2, 3), (1, 2));
    }
}

impl Network<6> for Networks {
    #[inline(always)]
    fn sort(v: &mut [u16; 6]) {
        exchange!(v;
            (0, 5), (1, 3), (2, 4),
            (1, 2), (3, 4),
            (0, 3), (2, 5),
            (0, 1), (2, 3), (4, 5),
            (1, 2), (3, 4),
        );
    }
}

impl Network<8> for Networks {
    #[inline(always)]
    fn sort(v: &mut [u16; 8]) {
        exchange!(v;
            (0, 2), (1, 3), (4, 6), (5, 7),
            (0, 4), (1, 5), (2, 6), (3, 7),
            (0, 1), (2, 3), (4, 5), (6, 7),
            (2, 4), (3, 5),
            (1, 4), (3, 6),
            (1, 2), (3, 4), (5, 6),
        );
    }
}

/// Surviving flip prefixes of one level: per survivor its flip mask (bit `i` = joint `i`) and its
/// tendons' prefix codes in input order, one byte per tendon (tendon `j` in byte `j`).
#[derive(Debug, Clone)]
struct Survivors {
    flips: [u32; MAX_SURVIVORS],
    codes: [u64; MAX_SURVIVORS],
    len: usize,
}

impl Survivors {
    fn push(&mut self, flips: u32, codes: u64) {
        self.flips[self.len] = flips;
        self.codes[self.len] = codes;
        self.len += 1;
    }
}

/// The fast path's survivor lists, kept in the workspace so that a call initializes nothing.
#[derive(Debug, Clone)]
pub(super) struct Scratch {
    levels: [Survivors; 2],
}

impl Default for Scratch {
    fn default() -> Self {
        let empty = Survivors {
            flips: [0; MAX_SURVIVORS],
            codes: [0; MAX_SURVIVORS],
            len: 0,
        };
        Scratch {
            levels: [empty.clone(), empty],
        }
    }
}

/// Bytes `0x01`.
const LOW: u64 = 0x0101_0101_0101_0101;

/// Per joint column: the digits of eq 30 of its tendons (`+1` → 2, `0` → 0, `−1` → 1), one byte
/// per tendon (tendon `j` in byte `j`), unflipped and flipped. Branch-free: the two low bits of
/// an entry are `00`, `01`, `11` for 0, +1, −1, i.e. the flipped digit plus its high bit.
#[inline(always)]
fn column_digits(m: usize, n: usize, entries: &[i8]) -> [[u64; 2]; SMALL_N] {
    let mut bits = [0u64; SMALL_N];
    for (j, row) in entries.chunks_exact(n).take(m).enumerate() {
        for (b, &e) in bits.iter_mut().zip(row) {
            *b |= u64::from(e as u8 & 3) << (8 * j);
        }
    }
    let mut columns = [[0u64; 2]; SMALL_N];
    for (column, &b) in columns.iter_mut().zip(&bits).take(n) {
        let flipped = b - (b >> 1 & LOW);
        let kept = (flipped & LOW) << 1 | (flipped >> 1 & LOW);
        *column = [kept, flipped];
    }
    columns
}

/// Levels (joints `0..COUNTED_LEVELS`, 0-based) whose rows are compared by [`counted_row`]
/// instead of sorting: at most 3 prefix values.
const COUNTED_LEVELS: usize = 2;

/// Per byte `0x01` where `x` has a zero byte, else `0x00` (exact: no borrow between bytes).
#[inline(always)]
fn zero_bytes(x: u64) -> u64 {
    const SEVEN: u64 = 0x7f7f_7f7f_7f7f_7f7f;
    !(((x & SEVEN) + SEVEN) | x | SEVEN) >> 7
}

/// Row `k + 1` of `C` of the unflipped child, as a comparable key, from the survivor's prefix
/// `codes` (one byte per tendon, below `prefixes = 3ᵏ`) and the joint's unflipped `digits`.
///
/// The row lists, block by block of equal prefix in descending order, `2^a 1^b 0^z` with `a`,
/// `b` the block's numbers of digits 2 and 1; survivors share the block sizes, so rows compare
/// as the sequences `(a, b)` by block, here one byte `a·16 + b` per prefix value, the largest
/// prefix most significant (absent prefixes give zero bytes for every survivor). The flipped
/// child swaps `a` and `b`: [`swap_nibbles`].
#[inline(always)]
fn counted_row(codes: u64, digits: u64, prefixes: usize) -> u128 {
    let (plus, minus) = (digits >> 1 & LOW, digits & LOW);
    (0..prefixes as u64).rev().fold(0u128, |key, v| {
        let block = zero_bytes(codes ^ (v * LOW));
        // Bytes are 0 or 1, so the top byte of the product is their sum.
        let a = (block & plus).wrapping_mul(LOW) >> 56;
        let b = (block & minus).wrapping_mul(LOW) >> 56;
        key << 8 | u128::from(a << 4 | b)
    })
}

/// Swaps the two nibbles of every byte: the counted row of the other sign.
#[inline(always)]
fn swap_nibbles(key: u128) -> u128 {
    const LOW_NIBBLES: u128 = 0x0f0f_0f0f_0f0f_0f0f_0f0f_0f0f_0f0f_0f0f;
    (key >> 4 & LOW_NIBBLES) | (key & LOW_NIBBLES) << 4
}

/// Canonicalizes the m×n matrix with row-major `entries` (m ≤ 8, n ≤ 5, entries in {-1, 0, 1};
/// others are read by their two low bits); writes the tendon order into `order` and returns the
/// flip mask (bit `i` = joint `i` negated).
pub(super) fn run(
    scratch: &mut Scratch,
    m: usize,
    n: usize,
    entries: &[i8],
    order: &mut Vec<u16>,
) -> u64 {
    debug_assert!(m <= SMALL_M && n <= SMALL_N && entries.len() == m * n);
    match m {
        0..=4 => finish(search::<4>(scratch, m, n, entries), m, order),
        5..=6 => finish(search::<6>(scratch, m, n, entries), m, order),
        _ => finish(search::<8>(scratch, m, n, entries), m, order),
    }
}

/// Writes the tendon order carried by the first `m` sorted lanes into `order`; returns `flips`
/// widened.
fn finish<const L: usize>((flips, sorted): (u32, [u16; L]), m: usize, order: &mut Vec<u16>) -> u64 {
    order.clear();
    order.extend(
        sorted[..m]
            .iter()
            .map(|&v| (SMALL_M - 1) as u16 - (v & ((1 << INDEX_BITS) - 1))),
    );
    u64::from(flips)
}

/// The search with `L ≥ m` sorting lanes: the winning flip mask and its sorted lanes.
#[inline(always)]
fn search<const L: usize>(
    scratch: &mut Scratch,
    m: usize,
    n: usize,
    entries: &[i8],
) -> (u32, [u16; L])
where
    Networks: Network<L>,
{
    // Lane j: index bits `7 − j`; padding lanes stay 0 and sort last.
    let mut index = [0u16; L];
    for (j, x) in index.iter_mut().enumerate().take(m) {
        *x = (SMALL_M - 1 - j) as u16;
    }
    let sort = |codes: u64| {
        let mut v = [0u16; L];
        for j in 0..L {
            v[j] = (((codes >> (8 * j)) & 0xff) as u16) << INDEX_BITS | index[j];
        }
        Networks::sort(&mut v);
        // Two u64 halves (lanes 0..4 high): cheaper than 128-bit shifts.
        let half = |lanes: &[u16]| lanes.iter().fold(0u64, |acc, &x| acc << 16 | u64::from(x));
        let split = L.min(4);
        let packed =
            (u128::from(half(&v[..split])) << 64 | u128::from(half(&v[split..]))) & CODE_MASK;
        (packed, v)
    };
    let columns = column_digits(m, n, entries);
    let [first, second] = &mut scratch.levels;
    let (mut cur, mut next) = (first, second);
    cur.len = 0;
    cur.push(0, 0);
    // The winner's sorted lanes, when its level was compared by sorting.
    let mut winner = None;
    for (k, &digits) in columns.iter().enumerate().take(n) {
        let zero = digits[0] == 0;
        let signs = 2 - usize::from(zero);
        next.len = 0;
        let mut best = 0u128;
        for c in 0..cur.len {
            let counted = (k < COUNTED_LEVELS).then(|| {
                let key = counted_row(cur.codes[c], digits[0], 3usize.pow(k as u32));
                [key, swap_nibbles(key)]
            });
            for (f, &digits) in digits.iter().enumerate().take(signs) {
                // No byte overflows: codes stay below 3⁵.
                let child = cur.codes[c] * 3 + digits;
                let (key, sorted) = match counted {
                    Some(keys) => (keys[f], None),
                    None => {
                        let (key, sorted) = sort(child);
                        (key, Some(sorted))
                    }
                };
                if next.len > 0 && key < best {
                    continue;
                }
                if next.len == 0 || key > best {
                    best = key;
                    next.len = 0;
                    winner = sorted;
                }
                next.push(cur.flips[c] | (f as u32) << k, child);
            }
        }
        std::mem::swap(&mut cur, &mut next);
    }
    let sorted = winner.unwrap_or_else(|| sort(cur.codes[0]).1);
    (cur.flips[0], sorted)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 0-1 principle: a comparator network sorts every input when it sorts every 0/1 input.
    fn sorts_all_binary<const L: usize>()
    where
        Networks: Network<L>,
    {
        for bits in 0u32..1 << L {
            let mut v = [0u16; L];
            for (p, x) in v.iter_mut().enumerate() {
                *x = (bits >> p & 1) as u16;
            }
            Networks::sort(&mut v);
            assert!(v.windows(2).all(|w| w[0] >= w[1]), "{bits:b}: {v:?}");
        }
    }

    #[test]
    fn zero_bytes_is_exact() {
        let x = u64::from_le_bytes([0, 1, 0x80, 0, 0xff, 0x7f, 0, 2]);
        assert_eq!(zero_bytes(x), u64::from_le_bytes([1, 0, 0, 1, 0, 0, 1, 0]));
    }

    #[test]
    fn sorting_networks_sort() {
        sorts_all_binary::<8>();
        sorts_all_binary::<6>();
        sorts_all_binary::<4>();
    }
}
