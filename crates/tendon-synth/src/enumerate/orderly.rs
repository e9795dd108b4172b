//! Orderly generation of the orbits of the joint-flip group `Z₂ⁿ` on m-subsets of `V_n`.
//!
//! A set is represented by the ascending sequence of its point indices; its *orderly
//! representative* is the lexicographically smallest image under the `2ⁿ` flips. This choice is
//! hereditary: if `S = {s₁ < … < s_k}` is smallest in its orbit, so is `S \ {s_k}`. (Were
//! `g(S \ {s_k}) < S \ {s_k}` for some flip `g`, first differing at position `i`, then adding
//! `g s_k` anywhere keeps `gS` smaller than `S` at or before position `i`, as `s_k` comes last in
//! `S`.) So a depth-first search that appends points in increasing order and abandons every prefix
//! that is not smallest in its orbit reaches each orbit's representative exactly once, and nothing
//! else. The images `gS` are kept incrementally as bit sets (one OR per flip and point), and the
//! comparison is an XOR and a lowest-bit test ([`bits::cmp_lex`]). The flips with `gS = S` form
//! the stabilizer, so the orbit holds `2ⁿ / |Stab|` subsets.
//!
//! Feasibility is accumulated along the search as the union of the direction bit sets of the
//! chosen tendons (`hits`); when only feasible classes are wanted, a prefix is abandoned
//! as soon as even all remaining candidates together cannot cover the missing directions.

use super::bits::{self, Bits};
use super::space::Space;
use std::cmp::Ordering;

/// What a leaf of the search is reported with.
#[derive(Debug, Clone, Copy)]
pub struct Leaf<'a> {
    /// The orderly representative as ascending point indices.
    pub points: &'a [u16],
    /// `|Stab(S)|` in the flip group (≥ 1).
    pub stabilizer: u32,
    /// Whether the structure is feasible.
    pub feasible: bool,
}

/// The depth-first walker for one set size `m`; `W` words hold a point set.
pub struct Walker<'s, const W: usize> {
    space: &'s Space,
    m: usize,
    feasible_only: bool,
    chosen: Vec<u16>,
    sets: Vec<Bits<W>>,
    images: Vec<Bits<W>>,
    acc: Vec<u64>,
}

impl<'s, const W: usize> Walker<'s, W> {
    /// A walker for m-subsets; with `feasible_only` it prunes prefixes that cannot become feasible.
    pub fn new(space: &'s Space, m: usize, feasible_only: bool) -> Self {
        let g = space.flips();
        let words = space.hits.words;
        Walker {
            space,
            m,
            feasible_only,
            chosen: vec![0; m],
            sets: vec![[0; W]; m + 1],
            images: vec![[0; W]; (m + 1) * g],
            acc: vec![0; (m + 1) * words],
        }
    }

    /// Tries to append point `v` at depth `k` (k points chosen): returns the stabilizer size when
    /// the extended set is still smallest in its orbit, writing its state at depth `k + 1`.
    #[inline]
    fn extend(&mut self, k: usize, v: usize) -> Option<u32> {
        let g = self.space.flips();
        let npoints = self.space.points();
        let set = bits::with(self.sets[k], v);
        let mut stabilizer = 1;
        for h in 0..g {
            let image = bits::with(
                self.images[k * g + h],
                usize::from(self.space.images[h * npoints + v]),
            );
            match bits::cmp_lex(&image, &set) {
                Ordering::Less => return None,
                Ordering::Equal => stabilizer += 1,
                Ordering::Greater => {}
            }
            self.images[(k + 1) * g + h] = image;
        }
        self.sets[k + 1] = set;
        self.chosen[k] = v as u16;
        Some(stabilizer)
    }

    /// Accumulates the direction bit set of depth `k + 1` (point `v` appended at depth `k`).
    #[inline]
    fn accumulate(&mut self, k: usize, v: usize) {
        let w = self.space.hits.words;
        let (lo, hi) = self.acc.split_at_mut((k + 1) * w);
        hi[..w].copy_from_slice(&lo[k * w..]);
        bits::or_into(&mut hi[..w], self.space.hits.of(v));
    }

    /// Whether the set of depth `k` plus point `v` hits every direction (early exit).
    #[inline]
    fn feasible_with(&self, k: usize, v: usize) -> bool {
        bits::covers2(
            self.covered(k),
            self.space.hits.of(v),
            &self.space.hits.full,
        )
    }

    fn covered(&self, k: usize) -> &[u64] {
        let w = self.space.hits.words;
        &self.acc[k * w..(k + 1) * w]
    }

    /// Sets up the state of `prefix` (an orderly prefix); false when it is not one.
    fn start(&mut self, prefix: &[u16]) -> bool {
        prefix.iter().enumerate().all(|(k, &v)| {
            let ok = self.extend(k, usize::from(v)).is_some();
            self.accumulate(k, usize::from(v));
            ok
        })
    }

    /// Visits every orderly m-set extending `prefix`, in increasing lexicographic order.
    pub fn run(&mut self, prefix: &[u16], leaf: &mut impl FnMut(Leaf<'_>)) {
        if prefix.len() > self.m || !self.start(prefix) {
            return;
        }
        let begin = prefix.last().map_or(0, |&v| usize::from(v) + 1);
        if prefix.len() == self.m {
            // The prefix is a whole set: report it with its stabilizer.
            let (k, v) = (self.m - 1, usize::from(prefix[self.m - 1]));
            let stabilizer = self.stabilizer_of(self.m);
            self.report(k, v, stabilizer, leaf);
            return;
        }
        self.descend(prefix.len(), begin, leaf);
    }

    fn stabilizer_of(&self, k: usize) -> u32 {
        let g = self.space.flips();
        1 + (0..g)
            .filter(|&h| self.images[k * g + h] == self.sets[k])
            .count() as u32
    }

    /// Reports the set of depth `k` plus point `v` (already extended) as a leaf.
    fn report(&self, k: usize, v: usize, stabilizer: u32, leaf: &mut impl FnMut(Leaf<'_>)) {
        let feasible = self.feasible_with(k, v);
        if feasible || !self.feasible_only {
            leaf(Leaf {
                points: &self.chosen,
                stabilizer,
                feasible,
            });
        }
    }

    fn descend(&mut self, k: usize, begin: usize, leaf: &mut impl FnMut(Leaf<'_>)) {
        let npoints = self.space.points();
        let last = npoints + k + 1 - self.m;
        for v in begin..last {
            let Some(stabilizer) = self.extend(k, v) else {
                continue;
            };
            if k + 1 == self.m {
                self.report(k, v, stabilizer, leaf);
                continue;
            }
            self.accumulate(k, v);
            if !self.feasible_only
                || bits::covers2(
                    self.covered(k + 1),
                    self.space.suffix(v + 1),
                    &self.space.hits.full,
                )
            {
                self.descend(k + 1, v + 1, leaf);
            }
        }
    }

    /// The work units of a parallel or sharded run: orderly prefixes, in lexicographic order,
    /// whose subtrees together hold every orderly m-set once. A prefix is split into its orderly
    /// children while its completion count without pruning, `C(N − 1 − last, m − k)` (an upper
    /// bound of the m-sets below it), exceeds `budget`; each unit comes with that bound as its cost
    /// estimate.
    pub fn units(&mut self, budget: f64) -> Vec<(Vec<u16>, f64)> {
        let npoints = self.space.points();
        let binomial = Binomials::new(npoints, self.m);
        let mut out = Vec::new();
        let root = binomial.get(npoints, self.m);
        if root <= budget || self.m <= 1 {
            out.push((Vec::new(), root));
        } else {
            self.split(0, 0, budget, &binomial, &mut out);
        }
        out
    }

    fn split(
        &mut self,
        k: usize,
        begin: usize,
        budget: f64,
        binomial: &Binomials,
        out: &mut Vec<(Vec<u16>, f64)>,
    ) {
        let npoints = self.space.points();
        let last = npoints + k + 1 - self.m;
        for v in begin..last {
            if self.extend(k, v).is_none() {
                continue;
            }
            self.accumulate(k, v);
            if self.feasible_only
                && !bits::covers2(
                    self.covered(k + 1),
                    self.space.suffix(v + 1),
                    &self.space.hits.full,
                )
            {
                continue;
            }
            let cost = binomial.get(npoints - 1 - v, self.m - k - 1);
            if cost <= budget || k + 2 >= self.m {
                out.push((self.chosen[..=k].to_vec(), cost));
            } else {
                self.split(k + 1, v + 1, budget, binomial, out);
            }
        }
    }
}

/// Binomial coefficients `C(i, j)` for `i ≤ N`, `j ≤ m` as `f64` (they overflow integers for
/// n = 5).
struct Binomials {
    cols: usize,
    table: Vec<f64>,
}

impl Binomials {
    fn new(n: usize, m: usize) -> Self {
        let cols = m + 1;
        let mut table = vec![0.0; (n + 1) * cols];
        for i in 0..=n {
            table[i * cols] = 1.0;
            for j in 1..=m.min(i) {
                table[i * cols + j] = table[(i - 1) * cols + j - 1]
                    + if j < i {
                        table[(i - 1) * cols + j]
                    } else {
                        0.0
                    };
            }
        }
        Binomials { cols, table }
    }

    fn get(&self, i: usize, j: usize) -> f64 {
        self.table[i * self.cols + j]
    }
}
