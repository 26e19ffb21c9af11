//! Small dense symmetric positive-definite solves on fixed arrays (no allocation).
// The kernel indexes rows and columns of one matrix with several indices.
#![allow(clippy::needless_range_loop)]

/// Solve `a·x = b` for symmetric positive-definite `a` by Cholesky; `b` is overwritten with
/// `x`. Returns `false` (and leaves `b` unspecified) when `a` is not positive definite. The
/// size is the array's (a constant: the loops unroll; it runs in the vehicle's right-hand
/// side).
pub(crate) fn solve_spd<const M: usize>(a: &mut [[f64; M]; M], b: &mut [f64; M]) -> bool {
    if !cholesky(a) {
        return false;
    }
    solve_factored(a, b);
    true
}

/// The lower Cholesky factor L of `a` (`a = L·Lᵀ`) in place, in its lower triangle;
/// `false` when `a` is not positive definite.
pub(crate) fn cholesky<const M: usize>(a: &mut [[f64; M]; M]) -> bool {
    for j in 0..M {
        let mut d = a[j][j];
        for k in 0..j {
            d -= a[j][k] * a[j][k];
        }
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let d = d.sqrt();
        a[j][j] = d;
        for i in j + 1..M {
            let mut s = a[i][j];
            for k in 0..j {
                s -= a[i][k] * a[j][k];
            }
            a[i][j] = s / d;
        }
    }
    true
}

/// `L·Lᵀ·x = b` for the factor of [`cholesky`]: `L·y = b`, then `Lᵀ·x = y`; `b` becomes `x`.
pub(crate) fn solve_factored<const M: usize>(l: &[[f64; M]; M], b: &mut [f64; M]) {
    for i in 0..M {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i][k] * b[k];
        }
        b[i] = s / l[i][i];
    }
    for i in (0..M).rev() {
        let mut s = b[i];
        for k in i + 1..M {
            s -= l[k][i] * b[k];
        }
        b[i] = s / l[i][i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_known_system() {
        // a = [[4, 2, 0], [2, 5, 1], [0, 1, 3]], x = [1, -2, 3] → b = a·x.
        let a0 = [[4.0, 2.0, 0.0], [2.0, 5.0, 1.0], [0.0, 1.0, 3.0]];
        let x = [1.0, -2.0, 3.0];
        let mut b = [0.0; 3];
        for i in 0..3 {
            b[i] = (0..3).map(|j| a0[i][j] * x[j]).sum();
        }
        let mut a = a0;
        assert!(solve_spd(&mut a, &mut b));
        for i in 0..3 {
            assert!((b[i] - x[i]).abs() < 1e-12);
        }
        let mut bad = [[1.0, 2.0], [2.0, 1.0]];
        assert!(!solve_spd(&mut bad, &mut [1.0, 1.0]));
    }
}
