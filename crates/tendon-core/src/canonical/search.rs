//! The fast canonicalizer behind [`canonical`](super::canonical): a reusable workspace that
//! performs no heap allocation once warmed up (its buffers only grow).
//!
//! Method (Ludvig Algorithm 3, Step 2, made exact). Fix the joint flips `s ∈ {±1}ⁿ`. Reading the
//! code matrix `C` (eq 30) row by row, row 1 is largest when the tendons are ordered by their
//! joint-1 digit, descending; among those orders row 2 is largest when ties are broken by the
//! joint-2 digit, and so on. So for fixed flips the best tendon order is the descending
//! lexicographic sort of the tendons' digit tuples `(d₁, …, dₙ)`, and rows `1..k` of the result are
//! exactly the sorted list of the tendons' `k`-digit prefixes. The canonical form is the maximum
//! over the `2ⁿ` flips, and it is found joint by joint: the flips of joints `1..k` that give the
//! largest rows `1..k` all yield the same sorted prefix list, so only those survive to joint
//! `k + 1` (a breadth-first search over flip prefixes with pruning). A joint column of zeros is
//! never flipped (both signs give the same matrix).
//!
//! Matrices with at most 8 tendons and 5 joints go to the fast path of the `small` module, which
//! uses the same order but picks the candidate flips from the largest tendon and compares whole
//! sorted sequences as packed integers.

use super::small::{self, SMALL_M, SMALL_N};
use crate::error::{Result, TendonError};

/// Largest number of joints the canonicalizer accepts (flips are kept in a `u64` bit mask).
pub const MAX_JOINTS: usize = 64;

/// Key levels after which the prefix keys are compressed to ranks (3³⁹ < 2⁶³ keeps `key·3 + 2`
/// inside `u64`).
const LEVELS_PER_KEY: usize = 39;

/// Base-3 digit of a normalized entry under a flip sign, eq (30): 0 → 0, −1 → 1, +1 → 2.
#[inline]
pub fn digit(entry: i8, flip: bool) -> u64 {
    match (entry, flip) {
        (0, _) => 0,
        (1, false) | (-1, true) => 2,
        _ => 1,
    }
}

/// Surviving flip prefixes of one level: per candidate its flip mask, its tendon order and the
/// sorted prefix keys (stride `m`).
#[derive(Debug, Default, Clone)]
struct Level {
    flips: Vec<u64>,
    order: Vec<u16>,
    keys: Vec<u64>,
}

impl Level {
    fn clear(&mut self) {
        self.flips.clear();
        self.order.clear();
        self.keys.clear();
    }

    fn push(&mut self, flips: u64, order: &[u16], keys: &[u64]) {
        self.flips.push(flips);
        self.order.extend_from_slice(order);
        self.keys.extend_from_slice(keys);
    }

    fn len(&self) -> usize {
        self.flips.len()
    }
}

/// Reusable workspace computing canonical forms of m×n normalized matrices given as row-major
/// `i8` entries. After [`canonicalize`](Self::canonicalize), [`permutation`](Self::permutation)
/// and [`flips`](Self::flips) describe the group element that maps the input to the canonical
/// matrix: canonical row `p` = input row `permutation()[p]` with joint `i` negated when bit `i`
/// of `flips()` is set.
#[derive(Debug, Default, Clone)]
pub struct Canonicalizer {
    m: usize,
    n: usize,
    cur: Level,
    next: Level,
    best: Vec<u64>,
    tmp_keys: Vec<u64>,
    tmp_order: Vec<u16>,
    small: small::Scratch,
    /// Result of the last call: tendon order and flip mask.
    order: Vec<u16>,
    flip_mask: u64,
}

impl Canonicalizer {
    /// An empty workspace.
    pub fn new() -> Self {
        Self::default()
    }

    /// Computes the canonical form of the m×n matrix with row-major `entries` (each in {-1,0,1}).
    /// Errors when the shape is empty, the entries do not fit it, `m > 65535` or `n > 64`.
    /// Matrices with at most 8 tendons and 5 joints take the fast path (module docs), larger
    /// ones the general breadth-first search.
    pub fn canonicalize(&mut self, m: usize, n: usize, entries: &[i8]) -> Result<()> {
        self.check(m, n, entries)?;
        if m <= SMALL_M && n <= SMALL_N {
            self.flip_mask = small::run(&mut self.small, m, n, entries, &mut self.order);
        } else {
            self.general(entries);
        }
        Ok(())
    }

    /// As [`canonicalize`](Self::canonicalize), always with the general path (the cross-check
    /// and benchmark baseline of the fast path). Ties may be broken differently, the canonical
    /// matrix is the same.
    pub fn canonicalize_general(&mut self, m: usize, n: usize, entries: &[i8]) -> Result<()> {
        self.check(m, n, entries)?;
        self.general(entries);
        Ok(())
    }

    /// Validates the shape and records it.
    fn check(&mut self, m: usize, n: usize, entries: &[i8]) -> Result<()> {
        if m == 0 || n == 0 || entries.len() != m * n {
            return Err(TendonError::Dimension {
                what: format!("entries of a {m}x{n} matrix"),
                expected: m * n,
                found: entries.len(),
            });
        }
        if n > MAX_JOINTS || m > usize::from(u16::MAX) {
            return Err(TendonError::InvalidArgument(format!(
                "canonical forms support at most {MAX_JOINTS} joints and 65535 tendons, got {m}x{n}"
            )));
        }
        self.m = m;
        self.n = n;
        Ok(())
    }

    /// The general path (any m, n ≤ 64): breadth-first over flip prefixes with sorted keys.
    fn general(&mut self, entries: &[i8]) {
        let (m, n) = (self.m, self.n);
        self.cur.clear();
        self.tmp_order.clear();
        self.tmp_order.extend((0..m).map(|j| j as u16));
        self.tmp_keys.clear();
        self.tmp_keys.resize(m, 0);
        self.cur.push(0, &self.tmp_order, &self.tmp_keys);
        for k in 0..n {
            self.step(k, entries);
            std::mem::swap(&mut self.cur, &mut self.next);
            if (k + 1) % LEVELS_PER_KEY == 0 {
                self.compress_keys();
            }
        }
        self.order.clear();
        self.order.extend_from_slice(&self.cur.order[..m]);
        self.flip_mask = self.cur.flips[0];
    }

    /// Extends every surviving flip prefix by joint `k` with both signs, keeping the maxima.
    fn step(&mut self, k: usize, entries: &[i8]) {
        let (m, n) = (self.m, self.n);
        let zero_column = (0..m).all(|j| entries[j * n + k] == 0);
        self.next.clear();
        for c in 0..self.cur.len() {
            for flip in [false, true] {
                if flip && zero_column {
                    continue;
                }
                self.tmp_order
                    .copy_from_slice(&self.cur.order[c * m..(c + 1) * m]);
                for p in 0..m {
                    let j = usize::from(self.tmp_order[p]);
                    self.tmp_keys[p] =
                        self.cur.keys[c * m + p] * 3 + digit(entries[j * n + k], flip);
                }
                sort_descending(&mut self.tmp_keys, &mut self.tmp_order);
                let ordering = if self.next.len() == 0 {
                    std::cmp::Ordering::Greater
                } else {
                    self.tmp_keys.as_slice().cmp(self.best.as_slice())
                };
                let flips = self.cur.flips[c] | (u64::from(flip) << k);
                match ordering {
                    std::cmp::Ordering::Greater => {
                        self.next.clear();
                        self.best.clear();
                        self.best.extend_from_slice(&self.tmp_keys);
                        self.next.push(flips, &self.tmp_order, &self.tmp_keys);
                    }
                    std::cmp::Ordering::Equal => {
                        self.next.push(flips, &self.tmp_order, &self.tmp_keys);
                    }
                    std::cmp::Ordering::Less => {}
                }
            }
        }
    }

    /// Replaces the keys by order-preserving ranks (all survivors share one sorted key list).
    fn compress_keys(&mut self) {
        let m = self.m;
        let mut distinct = 0u64;
        for p in 0..m {
            if p > 0 && self.cur.keys[p] != self.cur.keys[p - 1] {
                distinct += 1;
            }
            self.best[p] = distinct;
        }
        for c in 0..self.cur.len() {
            for p in 0..m {
                self.cur.keys[c * m + p] = distinct - self.best[p];
            }
        }
    }

    /// The tendon permutation of the last result: canonical row `p` is input row `permutation()[p]`.
    pub fn permutation(&self) -> &[u16] {
        &self.order
    }

    /// The joint flips of the last result: bit `i` set = joint `i` (0-based) negated.
    pub fn flips(&self) -> u64 {
        self.flip_mask
    }

    /// Writes the canonical matrix of the last result (row-major) into `out` (length m·n).
    pub fn write_canonical(&self, entries: &[i8], out: &mut [i8]) {
        let (m, n) = (self.m, self.n);
        debug_assert_eq!(out.len(), m * n);
        // Per joint 0 or -1; `(e ^ s) - s` negates `e` exactly when `s = -1`, without branches.
        let mut signs = [0i8; MAX_JOINTS];
        for (i, s) in signs.iter_mut().enumerate().take(n) {
            *s = -((self.flip_mask >> i & 1) as i8);
        }
        for (row, &j) in out.chunks_exact_mut(n).zip(self.permutation()) {
            let j = usize::from(j);
            for ((o, &e), &s) in row.iter_mut().zip(&entries[j * n..(j + 1) * n]).zip(&signs) {
                *o = (e ^ s).wrapping_sub(s);
            }
        }
    }
}

/// Stable insertion sort of `keys` (descending) carrying `order` along; the input is sorted by
/// the previous level's keys, so only ties of that level move.
#[inline]
fn sort_descending(keys: &mut [u64], order: &mut [u16]) {
    for p in 1..keys.len() {
        let (key, who) = (keys[p], order[p]);
        let mut q = p;
        while q > 0 && keys[q - 1] < key {
            keys[q] = keys[q - 1];
            order[q] = order[q - 1];
            q -= 1;
        }
        keys[q] = key;
        order[q] = who;
    }
}
