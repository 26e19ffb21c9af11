//! Small dense symmetric positive-definite solves on fixed arrays (no allocation).
// The kernel indexes rows and columns of one matrix with several indices.
#![allow(clippy::needless_range_loop)]

/// Solve `a·x = b` for symmetric positive-definite `a` by Cholesky; `b` is overwritten with
/// `x`. Returns `false` (and leaves `b` unspecified) when `a` is not positive definite. The
/// size is the array's (a constant: the loops unroll; it runs in the vehicle's right-hand
/// side).
pub(crate) fn solve_spd<const M: usize>(a: &mut [[f64; M]; M], b: &mut [f64; M]) -> bool {
    let n = M;
    // In-place lower Cholesky factor L (a = L·Lᵀ) in the lower triangle.
    for j in 0..n {
        let mut d = a[j][j];
        for k in 0..j {
            d -= a[j][k] * a[j][k];
        }
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let d = d.sqrt();
        a[j][j] = d;
        for i in j + 1..n {
            let mut s = a[i][j];
            for k in 0..j {
                s -= a[i][k] * a[j][k];
            }
            a[i][j] = s / d;
        }
    }
    // L·y = b, then Lᵀ·x = y.
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= a[i][k] * b[k];
        }
        b[i] = s / a[i][i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= a[k][i] * b[k];
        }
        b[i] = s / a[i][i];
    }
    true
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
