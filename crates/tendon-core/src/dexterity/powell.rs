//! Powell's derivative-free minimization (conjugate directions with line searches; Press et
//! al., Numerical Recipes §10.7), used to optimize the spherical mechanism (section 5.2).

/// Result of [`powell`].
#[derive(Debug, Clone, PartialEq)]
pub struct PowellResult {
    /// The minimizer found.
    pub x: Vec<f64>,
    /// The minimum value.
    pub value: f64,
    /// Objective evaluations.
    pub evaluations: usize,
}

/// Minimizes `f` from `x0` with initial step `step` until an iteration improves by less than
/// `tol` (relative) or `max_iter` iterations pass.
pub fn powell(
    mut f: impl FnMut(&[f64]) -> f64,
    x0: &[f64],
    step: f64,
    tol: f64,
    max_iter: usize,
) -> PowellResult {
    let d = x0.len();
    let mut dirs: Vec<Vec<f64>> = (0..d)
        .map(|i| (0..d).map(|k| if k == i { step } else { 0.0 }).collect())
        .collect();
    let mut evals = 0usize;
    let mut eval = |x: &[f64]| {
        evals += 1;
        f(x)
    };
    let mut x = x0.to_vec();
    let mut fx = eval(&x);
    for _ in 0..max_iter {
        let (x_start, f_start) = (x.clone(), fx);
        let (mut big_drop, mut big_i) = (0.0, 0);
        for (i, dir) in dirs.iter().enumerate() {
            let before = fx;
            let (t, ft) = line_min(&mut eval, &x, dir, fx);
            axpy(&mut x, t, dir);
            fx = ft;
            if before - fx > big_drop {
                big_drop = before - fx;
                big_i = i;
            }
        }
        if 2.0 * (f_start - fx) <= tol * (f_start.abs() + fx.abs()) + 1e-300 {
            break;
        }
        let new_dir: Vec<f64> = x.iter().zip(&x_start).map(|(a, b)| a - b).collect();
        let (t, ft) = line_min(&mut eval, &x, &new_dir, fx);
        if ft < fx {
            axpy(&mut x, t, &new_dir);
            fx = ft;
            dirs.remove(big_i);
            dirs.push(new_dir);
        }
    }
    PowellResult {
        x,
        value: fx,
        evaluations: evals,
    }
}

fn axpy(x: &mut [f64], t: f64, d: &[f64]) {
    for (a, b) in x.iter_mut().zip(d) {
        *a += t * b;
    }
}

/// Minimizes `t ↦ f(x + t d)`: bracketing by golden expansion, then golden-section search.
fn line_min(f: &mut impl FnMut(&[f64]) -> f64, x: &[f64], d: &[f64], f0: f64) -> (f64, f64) {
    const G: f64 = 1.618_033_988_749_895;
    let mut at = |t: f64| {
        let p: Vec<f64> = x.iter().zip(d).map(|(a, b)| a + t * b).collect();
        f(&p)
    };
    // Bracket: a (worse) → b (better) → c, expanding until f rises again.
    let (mut a, mut b, mut fb) = (0.0, 1.0, at(1.0));
    if fb > f0 {
        (a, b, fb) = (1.0, 0.0, f0);
    }
    let mut c = b + G * (b - a);
    let mut fc = at(c);
    let mut guard = 0;
    while fc < fb && guard < 50 {
        (a, b, fb) = (b, c, fc);
        c = b + G * (b - a);
        fc = at(c);
        guard += 1;
    }
    // Golden section on [a, c] around b.
    let (mut lo, mut hi) = if a < c { (a, c) } else { (c, a) };
    let r = 1.0 / G;
    let mut x1 = hi - r * (hi - lo);
    let mut x2 = lo + r * (hi - lo);
    let (mut f1, mut f2) = (at(x1), at(x2));
    for _ in 0..40 {
        if f1 < f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - r * (hi - lo);
            f1 = at(x1);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + r * (hi - lo);
            f2 = at(x2);
        }
        if (hi - lo).abs() < 1e-10 * (1.0 + lo.abs()) {
            break;
        }
    }
    let (t, ft) = if f1 < f2 { (x1, f1) } else { (x2, f2) };
    if ft < fb && ft < f0 {
        (t, ft)
    } else if fb < f0 {
        (b, fb)
    } else {
        (0.0, f0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn minimizes_rosenbrock() {
        let r = powell(
            |x| (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2),
            &[-1.2, 1.0],
            0.5,
            1e-14,
            200,
        );
        assert!(
            (r.x[0] - 1.0).abs() < 1e-4 && (r.x[1] - 1.0).abs() < 1e-4,
            "{r:?}"
        );
    }
}
