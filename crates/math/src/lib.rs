//! Elementary functions: the platform's (`std`, fast, hardware `sqrt`) when the `std`
//! feature is on, else the pure-Rust `libm` (bare-metal `no_std` builds). Results agree to
//! within an ulp or two; nothing that uses them depends on bit-exact values
//! (docs/determinism.md says which builds give which bits).
//!
//! Why a crate: `sdu-model` and `sdu-ode` both need the switch and neither depends on the
//! other (the model knows no integrator), so the one copy lives below both. Each of them
//! turns this crate's `std` on with its own.

#![cfg_attr(not(feature = "std"), no_std)]

macro_rules! unary {
    ($($name:ident => $std:ident: $doc:literal),*) => {$(
        #[doc = $doc]
        #[inline]
        pub fn $name(x: f64) -> f64 {
            #[cfg(feature = "std")]
            { x.$std() }
            #[cfg(not(feature = "std"))]
            { libm::$name(x) }
        }
    )*};
}

unary!(
    cos => cos: "cos x (x in radians).",
    sin => sin: "sin x (x in radians).",
    tanh => tanh: "tanh x.",
    sqrt => sqrt: "√x (NaN below 0).",
    fabs => abs: "|x|.",
    floor => floor: "The largest whole number not above x.",
    round => round: "x to the nearest whole number, half away from zero."
);

/// `x^y`.
#[inline]
pub fn pow(x: f64, y: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.powf(y)
    }
    #[cfg(not(feature = "std"))]
    {
        libm::pow(x, y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_function_agrees_with_its_closed_form_values() {
        use core::f64::consts::{FRAC_PI_2, LN_2, PI};
        assert_eq!(cos(0.0), 1.0);
        assert!(fabs(cos(PI) + 1.0) < 1e-15);
        assert!(fabs(sin(FRAC_PI_2) - 1.0) < 1e-15);
        assert_eq!(sin(0.0), 0.0);
        assert_eq!(tanh(0.0), 0.0);
        // tanh(ln 2) = (4 - 1)/(4 + 1).
        assert!(fabs(tanh(LN_2) - 0.6) < 1e-15);
        assert_eq!(sqrt(2.25), 1.5);
        assert!(sqrt(-1.0).is_nan());
        assert_eq!(fabs(-2.5), 2.5);
        assert_eq!((floor(-1.5), floor(1.5)), (-2.0, 1.0));
        assert_eq!((round(2.5), round(-2.5), round(2.4)), (3.0, -3.0, 2.0));
        assert_eq!(pow(2.0, 10.0), 1024.0);
        assert!(fabs(pow(8.0, 1.0 / 3.0) - 2.0) < 1e-15);
    }
}
