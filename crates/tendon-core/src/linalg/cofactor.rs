//! The null vector of the transpose of a tall (n + 1) × n matrix by cofactors: `h_k = (−1)^k
//! det A₋ₖ` (A without row k). Expanding the determinant of `[A | a_i]` (a repeated column,
//! so zero) along its last column gives `Σ_k h_k a_ki = 0`, i.e. `Aᵀh = 0`; `h ≠ 0` iff rank
//! A = n, and then h spans the null space of Aᵀ. Used by the closed-form margin of Ludvig's
//! Lemma 3 ([`crate::feasibility::lp::margin_closed_form`]); with the particular solutions of
//! `Aᵀf = e_i` ([`unit_solutions`]) it gives every solution line of Algorithm 2's equations
//! (the workspace batch's blocked directions).

/// `f::<n>(args)`, the copy of `f` for n joints, n in 1..=[`MAX_COFACTOR_JOINTS`] (checked by
/// the caller).
macro_rules! for_joints {
    ($n:expr, $f:ident($($arg:expr),*)) => {
        match $n {
            1 => $f::<1>($($arg),*),
            2 => $f::<2>($($arg),*),
            3 => $f::<3>($($arg),*),
            4 => $f::<4>($($arg),*),
            5 => $f::<5>($($arg),*),
            6 => $f::<6>($($arg),*),
            7 => $f::<7>($($arg),*),
            _ => $f::<8>($($arg),*),
        }
    };
}

/// Largest n for which [`cofactor_null_vector`] is used (m determinants of n × n cost
/// O(n⁴); beyond it an LP is cheaper).
pub const MAX_COFACTOR_JOINTS: usize = 8;

/// `h_k = (−1)^k det A₋ₖ` of the rows `rows` ((n + 1) rows of n entries, n ≤
/// [`MAX_COFACTOR_JOINTS`]), or `None` for other shapes or when `‖h‖∞` is at most `1e-10`
/// times the largest Hadamard bound `Π_{j≠k} ‖a_j‖₂` (rank < n up to round-off).
pub fn cofactor_null_vector(rows: &[Vec<f64>]) -> Option<Vec<f64>> {
    let n = rows.first()?.len();
    if rows.iter().any(|r| r.len() != n) {
        return None;
    }
    let flat: Vec<f64> = rows.concat();
    cofactor_null_vector_flat(&flat, n)
}

/// [`cofactor_null_vector`] of the row-major entries `data` of an (n + 1) × n matrix.
pub fn cofactor_null_vector_flat(data: &[f64], n: usize) -> Option<Vec<f64>> {
    if n == 0 || n > MAX_COFACTOR_JOINTS || data.len() != (n + 1) * n {
        return None;
    }
    // one monomorphized copy per n: the loops unroll and the minors live on the stack
    for_joints!(n, cofactors(data))
}

/// [`cofactor_null_vector_flat`] for `N` joints (`data` has (N + 1) · N entries).
fn cofactors<const N: usize>(data: &[f64]) -> Option<Vec<f64>> {
    let m = N + 1;
    let row = |j: usize| -> [f64; N] { data[j * N..(j + 1) * N].try_into().expect("N entries") };
    let mut norms = [0.0f64; MAX_COFACTOR_JOINTS + 1];
    for (j, norm) in norms.iter_mut().enumerate().take(m) {
        *norm = row(j).iter().map(|x| x * x).sum::<f64>().sqrt();
    }
    let mut scale = 0.0f64;
    let mut h = Vec::with_capacity(m);
    for k in 0..m {
        let mut bound = 1.0;
        let mut work = [[0.0f64; N]; N];
        let mut r = 0;
        for (j, &norm) in norms.iter().enumerate().take(m) {
            if j != k {
                work[r] = row(j);
                bound *= norm;
                r += 1;
            }
        }
        scale = scale.max(bound);
        let det = determinant(&mut work);
        h.push(if k % 2 == 0 { det } else { -det });
    }
    let top = h.iter().fold(0.0f64, |t, x| t.max(x.abs()));
    (top > 1e-10 * scale).then_some(h)
}

/// The solutions `f⁰_i` of `Aᵀf = e_i` with `f_k = 0`, i = 1..n, of the (n + 1) × n row-major
/// `data` (n ≤ [`MAX_COFACTOR_JOINTS`]): A without row k is inverted by Gauss-Jordan
/// elimination with partial pivoting on the stack. Row i of `out` (n rows of n + 1) is
/// `f⁰_i`. `false` (and `out` unspecified) for other shapes or a zero pivot.
pub fn unit_solutions(data: &[f64], n: usize, k: usize, out: &mut [f64]) -> bool {
    let m = n + 1;
    if n == 0 || n > MAX_COFACTOR_JOINTS || data.len() != m * n || k >= m || out.len() != n * m {
        return false;
    }
    for_joints!(n, unit_solutions_of(data, k, out))
}

/// [`unit_solutions`] for `N` joints.
fn unit_solutions_of<const N: usize>(data: &[f64], k: usize, out: &mut [f64]) -> bool {
    let m = N + 1;
    // [Bᵀ | X] with B = A without row k (column c of Bᵀ is row rows[c] of A) and X = I,
    // reduced to [I | B⁻ᵀ]
    let mut rows = [0usize; N];
    for (c, j) in (0..m).filter(|&j| j != k).enumerate() {
        rows[c] = j;
    }
    let mut t = [[0.0f64; N]; N];
    let mut x = [[0.0f64; N]; N];
    for r in 0..N {
        for c in 0..N {
            t[r][c] = data[rows[c] * N + r];
        }
        x[r][r] = 1.0;
    }
    for c in 0..N {
        let mut p = c;
        for r in c + 1..N {
            if t[r][c].abs() > t[p][c].abs() {
                p = r;
            }
        }
        if t[p][c] == 0.0 {
            return false;
        }
        t.swap(p, c);
        x.swap(p, c);
        let inv = 1.0 / t[c][c];
        for v in &mut t[c][c..] {
            *v *= inv;
        }
        for v in &mut x[c] {
            *v *= inv;
        }
        let (tc, xc) = (t[c], x[c]);
        for r in 0..N {
            let f = t[r][c];
            if r != c && f != 0.0 {
                for q in c..N {
                    t[r][q] -= f * tc[q];
                }
                for q in 0..N {
                    x[r][q] -= f * xc[q];
                }
            }
        }
    }
    // f⁰_i[rows[c]] = X[c][i]
    out.fill(0.0);
    for i in 0..N {
        for c in 0..N {
            out[i * m + rows[c]] = x[c][i];
        }
    }
    true
}

/// Whether the cofactors `h` ([`cofactor_null_vector_flat`]) of the (n + 1) × n row-major
/// `data` prove rank n under the rule of [`mod@super::rank`] (σ_n above
/// [`super::rank_tolerance`]) without an SVD: σ_n(A) ≥ σ_n(A₋ₖ) (a row more never lowers the
/// smallest singular value) ≥ |det A₋ₖ| / ‖A₋ₖ‖_F^{n−1} (as |det B| = Π σ_i(B) ≤ σ_n(B)
/// σ_1(B)^{n−1}), while σ_max ≤ ‖A‖_F. The bound must clear twice the tolerance, so that an
/// SVD's round-off (about 1e-15 σ_max) cannot take its σ_n below it. `false` says nothing
/// (and is the answer for n > [`MAX_COFACTOR_JOINTS`]).
pub fn cofactors_prove_full_rank(data: &[f64], n: usize, h: &[f64]) -> bool {
    let m = n + 1;
    if n == 0 || n > MAX_COFACTOR_JOINTS || data.len() != m * n || h.len() != m {
        return false;
    }
    let mut sq = [0.0f64; MAX_COFACTOR_JOINTS + 1];
    for (j, s) in sq.iter_mut().enumerate().take(m) {
        *s = data[j * n..(j + 1) * n].iter().map(|x| x * x).sum();
    }
    let sq = &sq[..m];
    let total: f64 = sq.iter().sum();
    let tol = super::rank_tolerance(m, n, total.sqrt());
    (0..m).any(|k| {
        // summed without row k, not `total − sq[k]` (cancellation could shrink it)
        let frob = (0..m)
            .filter(|&j| j != k)
            .map(|j| sq[j])
            .sum::<f64>()
            .sqrt();
        frob > 0.0 && h[k].abs() / frob.powi(n as i32 - 1) > 2.0 * tol
    })
}

/// The determinant of the N × N matrix `a` (rows; overwritten) by Gaussian elimination with
/// partial pivoting (the last of equally large pivots).
fn determinant<const N: usize>(a: &mut [[f64; N]; N]) -> f64 {
    let mut det = 1.0;
    for c in 0..N {
        let mut p = c;
        for r in c + 1..N {
            if a[r][c].abs() >= a[p][c].abs() {
                p = r;
            }
        }
        let pivot = a[p][c];
        if pivot == 0.0 {
            return 0.0;
        }
        if p != c {
            a.swap(p, c);
            det = -det;
        }
        det *= pivot;
        let top = a[c];
        for row in a.iter_mut().skip(c + 1) {
            let f = row[c] / pivot;
            if f != 0.0 {
                for k in c..N {
                    row[k] -= f * top[k];
                }
            }
        }
    }
    det
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cofactors_span_the_null_space_of_the_transpose() {
        let rows = vec![
            vec![1.0, 0.5, -2.0],
            vec![-0.3, 1.0, 0.7],
            vec![0.2, -1.1, 0.4],
            vec![-0.9, 0.1, 1.3],
        ];
        let h = cofactor_null_vector(&rows).unwrap();
        for i in 0..3 {
            let s: f64 = rows.iter().zip(&h).map(|(r, hk)| hk * r[i]).sum();
            assert!(s.abs() < 1e-14, "{s}");
        }
        // Rank 2 (row 4 = row 1 + row 2, and row 3 = 2 row 1): no null vector of its own.
        let low = vec![
            vec![1.0, 0.5, -2.0],
            vec![-0.3, 1.0, 0.7],
            vec![2.0, 1.0, -4.0],
            vec![0.7, 1.5, -1.3],
        ];
        assert!(cofactor_null_vector(&low).is_none());
        assert!(cofactor_null_vector(&rows[..3]).is_none());
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(2000))]
        /// The rank certificate never claims rank n where the SVD rule of `super::rank`
        /// finds less: (n + 1) × n matrices whose last column is a combination of the others
        /// plus noise of 1e-k (k up to 18: from well conditioned to singular), rows scaled by
        /// up to 10^±4.
        #[test]
        fn certificate_agrees_with_the_svd_rule(
            n in 1usize..=7,
            k in 0i32..=18,
            seed in proptest::prelude::any::<u64>(),
        ) {
            use rand::{Rng, SeedableRng, rngs::StdRng};
            let mut rng = StdRng::seed_from_u64(seed);
            let m = n + 1;
            let mut data = vec![0.0; m * n];
            let mix: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
            for j in 0..m {
                let scale = 10f64.powf(rng.random_range(-4.0..4.0));
                let mut last = 0.0;
                for i in 0..n {
                    let x = rng.random_range(-1.0..1.0);
                    if i + 1 < n {
                        data[j * n + i] = scale * x;
                        last += mix[i] * x;
                    } else {
                        data[j * n + i] = scale * (last + 10f64.powi(-k) * x);
                    }
                }
            }
            if let Some(h) = cofactor_null_vector_flat(&data, n)
                && cofactors_prove_full_rank(&data, n, &h)
            {
                let a = nalgebra::DMatrix::from_row_slice(m, n, &data);
                let s = a.singular_values();
                proptest::prop_assert_eq!(
                    crate::linalg::rank_of_singular_values(m, n, s.as_slice()),
                    n,
                    "{:?}", data
                );
            }
        }
    }

    /// Well-conditioned matrices get the certificate (the fast path is the common one).
    #[test]
    fn certificate_holds_for_well_conditioned_matrices() {
        use rand::{Rng, SeedableRng, rngs::StdRng};
        let mut rng = StdRng::seed_from_u64(5);
        let mut proven = 0;
        for _ in 0..1000 {
            let n = rng.random_range(1..=6);
            let data: Vec<f64> = (0..(n + 1) * n)
                .map(|_| 0.01 * rng.random_range(-1.0..1.0))
                .collect();
            let h = cofactor_null_vector_flat(&data, n).unwrap();
            proven += usize::from(cofactors_prove_full_rank(&data, n, &h));
        }
        assert!(proven >= 990, "only {proven} of 1000 proven");
    }

    /// `Aᵀ f⁰_i = e_i` with `f⁰_i[k] = 0`.
    #[test]
    fn unit_solutions_solve_the_unit_torques() {
        use rand::{Rng, SeedableRng, rngs::StdRng};
        let mut rng = StdRng::seed_from_u64(7);
        for _ in 0..200 {
            let n = rng.random_range(1..=MAX_COFACTOR_JOINTS);
            let m = n + 1;
            let data: Vec<f64> = (0..m * n).map(|_| rng.random_range(-1.0..1.0)).collect();
            let k = rng.random_range(0..m);
            let mut out = vec![0.0; n * m];
            assert!(unit_solutions(&data, n, k, &mut out));
            for i in 0..n {
                let f = &out[i * m..(i + 1) * m];
                assert_eq!(f[k], 0.0);
                for c in 0..n {
                    let tau: f64 = (0..m).map(|j| data[j * n + c] * f[j]).sum();
                    let want = if c == i { 1.0 } else { 0.0 };
                    let size = f.iter().fold(1.0f64, |t, x| t.max(x.abs()));
                    assert!((tau - want).abs() < 1e-12 * size, "{tau} vs {want}");
                }
            }
        }
        assert!(!unit_solutions(
            &[1.0, 2.0, 2.0, 4.0, 0.0, 0.0],
            2,
            2,
            &mut [0.0; 6]
        ));
    }
}
