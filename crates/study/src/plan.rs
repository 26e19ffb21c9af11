//! The plan of a sweep: what the thesis did by hand ("values … discovered through an
//! iterative process", §4.2.1), as a grid or a seeded random design over any numeric
//! parameters ([`Axis`] per key: `KEY=LO..HI:N` or `KEY=A,B,C`) times categorical choices
//! (concept, frame, floor, …), and the map run index → point ([`Plan::point`]).
//!
//! Random sampling is a pure function of (seed, numeric index, parameter index) — the same
//! run index gives the same point in every shard and on every machine, which is what lets
//! a sweep be cut into shards at all.

use crate::SweepError;

/// The values one parameter takes.
#[derive(Clone, Debug, PartialEq)]
pub enum Axis {
    /// `LO..HI:N`: N points from LO to HI inclusive (grid); uniform in [LO, HI] (random).
    Range {
        /// Low end.
        lo: f64,
        /// High end.
        hi: f64,
        /// Grid points.
        n: usize,
    },
    /// `A,B,C`: these values (grid); a uniform choice among them (random).
    List(Vec<f64>),
}

impl Axis {
    /// Grid points.
    pub fn grid_len(&self) -> usize {
        match self {
            Axis::Range { n, .. } => *n,
            Axis::List(v) => v.len(),
        }
    }
    /// The `i`-th grid point.
    pub fn grid_value(&self, i: usize) -> f64 {
        match self {
            Axis::Range { lo, hi, n } => {
                if *n <= 1 {
                    *lo
                } else if i + 1 >= *n {
                    // The last point is HI itself, not HI give or take a rounding.
                    *hi
                } else {
                    lerp(*lo, *hi, (i as f64) / ((*n - 1) as f64))
                }
            }
            Axis::List(v) => v[i.min(v.len().saturating_sub(1))],
        }
    }
    /// The value for a uniform variate `u ∈ [0, 1)`.
    pub fn random_value(&self, u: f64) -> f64 {
        match self {
            Axis::Range { lo, hi, .. } => lerp(*lo, *hi, u),
            Axis::List(v) => {
                let k = ((u * v.len() as f64) as usize).min(v.len().saturating_sub(1));
                v[k]
            }
        }
    }
}

/// `lo + (hi − lo)·f` for `f ∈ [0, 1]`: inside `[lo, hi]` whatever the rounding (a range
/// ending at a key's declared limit must not step past it), and finite when `hi − lo`
/// overflows (`-1e308..1e308`).
fn lerp(lo: f64, hi: f64, f: f64) -> f64 {
    let span = hi - lo;
    let v = if span.is_finite() {
        lo + span * f
    } else {
        // Opposite signs (the span overflowed): neither product overflows.
        lo * (1.0 - f) + hi * f
    };
    // max/min, not clamp: clamp panics on an axis built with lo > hi.
    v.max(lo).min(hi)
}

/// A token of an argument as a reason quotes it: whole up to 32 characters, else cut with
/// its length (the argument is echoed beside the reason; a long one must not come twice).
pub(crate) fn token(s: &str) -> String {
    const MAX: usize = 32;
    let n = s.chars().count();
    if n <= MAX {
        return s.to_string();
    }
    let head: String = s.chars().take(MAX).collect();
    format!("{head}… ({n} characters)")
}

/// The first value of `values` that an earlier one equals, if any: the one check for a
/// value listed twice, in every list a study or a command takes (a choice key's names, a
/// numeric key's values, a category such as `--concept`, `sdu frequency --amplitude`), so
/// a duplicate is refused alike everywhere rather than run twice without a word.
pub fn first_repeat<T: PartialEq>(values: &[T]) -> Option<&T> {
    values
        .iter()
        .enumerate()
        .find(|(i, v)| values[..*i].contains(v))
        .map(|(_, v)| v)
}

/// One swept parameter (a configuration key).
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// The key, e.g. `strut.coilover.stiffness_n_per_m`.
    pub key: String,
    /// Its values.
    pub axis: Axis,
}

/// Parse `KEY=LO..HI:N`, `KEY=A,B,C` or `KEY=V`.
pub fn parse_param(arg: &str) -> Result<Param, SweepError> {
    let bad = |why: &str| SweepError::BadParam {
        arg: arg.to_string(),
        why: why.to_string(),
    };
    let Some((key, spec)) = arg.split_once('=') else {
        return Err(bad(
            "expected KEY=LO..HI:N or KEY=A,B,C, e.g. strut.coilover.stiffness_n_per_m=20000..60000:50",
        ));
    };
    let key = key.trim();
    let spec = spec.trim();
    if key.is_empty() || spec.is_empty() {
        return Err(bad("expected KEY=LO..HI:N or KEY=A,B,C"));
    }
    let num = |s: &str| -> Result<f64, SweepError> {
        let v: f64 = s
            .trim()
            .parse()
            .map_err(|_| bad(&format!("`{}` is not a number", token(s.trim()))))?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(bad("values must be finite"))
        }
    };
    let axis = if let Some((range, n)) = spec.split_once("..") {
        let (hi, n) = match n.split_once(':') {
            Some((hi, n)) => (hi, n),
            None => {
                return Err(bad(
                    "a range needs its number of points: LO..HI:N, e.g. 20000..60000:50",
                ));
            }
        };
        let lo = num(range)?;
        let hi = num(hi)?;
        let n: usize = n.trim().parse().map_err(|_| {
            bad(&format!(
                "`{}` is not a whole number of points",
                token(n.trim())
            ))
        })?;
        if n == 0 {
            return Err(bad("the range has no points (N = 0); N must be >= 1"));
        }
        if n == 1 && lo != hi {
            return Err(bad(
                "N = 1 is only allowed with LO = HI; use N >= 2 for a range",
            ));
        }
        if hi < lo {
            return Err(bad("HI must not be below LO"));
        }
        if n > 1 && lo == hi {
            return Err(bad(&format!(
                "LO = HI with N = {n} is one value listed {n} times; give N = 1, or HI above LO"
            )));
        }
        Axis::Range { lo, hi, n }
    } else {
        let v = spec
            .split(',')
            .map(num)
            .collect::<Result<Vec<f64>, SweepError>>()?;
        if let Some(r) = first_repeat(&v) {
            return Err(bad(&format!("`{}` is listed twice", sdu_params::Num(*r))));
        }
        Axis::List(v)
    };
    Ok(Param {
        key: key.to_string(),
        axis,
    })
}

/// A categorical dimension (e.g. `concept` with `coilover`, `oleo`).
#[derive(Clone, Debug, PartialEq)]
pub struct Category {
    /// Column name.
    pub name: String,
    /// Values, as written.
    pub values: Vec<String>,
}

/// Grid or random.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Sampling {
    /// Every combination of the parameters' grid points.
    Grid,
    /// `runs` points, each parameter drawn independently.
    Random {
        /// Points per category combination.
        runs: u64,
        /// Seed.
        seed: u64,
    },
}

/// A whole sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Categorical dimensions (outermost; the last varies fastest).
    pub categories: Vec<Category>,
    /// Numeric parameters.
    pub params: Vec<Param>,
    /// Grid or random.
    pub sampling: Sampling,
}

/// One run's coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// Run index.
    pub index: u64,
    /// Index into each category's values.
    pub categories: Vec<usize>,
    /// Parameter values, in `Plan::params` order.
    pub values: Vec<f64>,
}

/// Most runs one sweep may have.
pub const MAX_RUNS: u64 = 1 << 40;

impl Plan {
    /// Check the categories: each with values, none listed twice.
    pub fn check_categories(&self) -> Result<(), SweepError> {
        for c in &self.categories {
            if c.values.is_empty() {
                return Err(SweepError::BadPlan(format!("`{}` has no values", c.name)));
            }
            if let Some(r) = first_repeat(&c.values) {
                return Err(SweepError::Repeated {
                    category: c.name.clone(),
                    value: r.clone(),
                });
            }
        }
        Ok(())
    }

    /// Check the plan and return the number of runs.
    pub fn validate(&self) -> Result<u64, SweepError> {
        self.check_categories()?;
        for (i, p) in self.params.iter().enumerate() {
            if p.axis.grid_len() == 0 {
                return Err(SweepError::BadParam {
                    arg: p.key.clone(),
                    why: "no points".into(),
                });
            }
            if self.params[..i].iter().any(|q| q.key == p.key) {
                return Err(SweepError::BadParam {
                    arg: p.key.clone(),
                    why: "the key is swept twice".into(),
                });
            }
        }
        if let Sampling::Random { runs: 0, .. } = self.sampling {
            return Err(SweepError::NoRandomRuns);
        }
        let mut n: u64 = 1;
        for c in &self.categories {
            n = n
                .checked_mul(c.values.len() as u64)
                .ok_or(SweepError::TooManyRuns { max: MAX_RUNS })?;
        }
        n = n
            .checked_mul(self.numeric_len()?)
            .ok_or(SweepError::TooManyRuns { max: MAX_RUNS })?;
        if n > MAX_RUNS {
            return Err(SweepError::TooManyRuns { max: MAX_RUNS });
        }
        Ok(n)
    }

    /// Runs per category combination.
    pub fn numeric_len(&self) -> Result<u64, SweepError> {
        match self.sampling {
            Sampling::Random { runs, .. } => Ok(runs),
            Sampling::Grid => {
                let mut n: u64 = 1;
                for p in &self.params {
                    n = n.checked_mul(p.axis.grid_len() as u64).ok_or_else(|| {
                        SweepError::BadPlan("the grid has too many points".into())
                    })?;
                }
                Ok(n)
            }
        }
    }

    /// Total runs (0 if the plan is invalid).
    pub fn len(&self) -> u64 {
        self.validate().unwrap_or(0)
    }

    /// Whether the plan has no runs.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The coordinates of run `index` (`index < len()`).
    pub fn point(&self, index: u64) -> Point {
        let nl = self.numeric_len().unwrap_or(1).max(1);
        let mut cat_index = index / nl;
        let num_index = index % nl;
        let mut cats = vec![0; self.categories.len()];
        for (k, c) in self.categories.iter().enumerate().rev() {
            let m = c.values.len().max(1) as u64;
            cats[k] = (cat_index % m) as usize;
            cat_index /= m;
        }
        let values = match self.sampling {
            Sampling::Grid => {
                let mut rest = num_index;
                let mut v = vec![0.0; self.params.len()];
                for (j, p) in self.params.iter().enumerate().rev() {
                    let m = p.axis.grid_len().max(1) as u64;
                    v[j] = p.axis.grid_value((rest % m) as usize);
                    rest /= m;
                }
                v
            }
            Sampling::Random { seed, .. } => self
                .params
                .iter()
                .enumerate()
                .map(|(j, p)| p.axis.random_value(uniform(seed, num_index, j as u64)))
                .collect(),
        };
        Point {
            index,
            categories: cats,
            values,
        }
    }
}

/// SplitMix64 finaliser.
/// The seed of run `run` of a sweep seeded with `seed` (a SIL scenario's noise, faults…):
/// distinct per run, the same on every shard and thread.
pub fn run_seed(seed: u64, run: u64) -> u64 {
    mix(seed ^ mix(run.wrapping_add(0x5eed)))
}

fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A uniform variate in [0, 1) from (seed, run, parameter), independent of any order.
pub fn uniform(seed: u64, run: u64, param: u64) -> f64 {
    let h = mix(mix(mix(seed ^ 0x9e37_79b9_7f4a_7c15).wrapping_add(run)).wrapping_add(param));
    (h >> 11) as f64 / (1u64 << 53) as f64
}

impl Plan {
    /// A canonical text of the plan (categories with their values, parameters with their
    /// axes as exact bit patterns, the sampling with its seed), one item per line: the
    /// plan's part of a [`crate::SweepId`].
    pub fn describe(&self) -> String {
        let mut s = String::new();
        for c in &self.categories {
            s.push_str(&format!("category {:?}", c.name));
            for v in &c.values {
                s.push_str(&format!(" {v:?}"));
            }
            s.push('\n');
        }
        for p in &self.params {
            match &p.axis {
                Axis::Range { lo, hi, n } => s.push_str(&format!(
                    "param {:?} range {:016x} {:016x} {n}\n",
                    p.key,
                    lo.to_bits(),
                    hi.to_bits()
                )),
                Axis::List(v) => {
                    s.push_str(&format!("param {:?} list", p.key));
                    for x in v {
                        s.push_str(&format!(" {:016x}", x.to_bits()));
                    }
                    s.push('\n');
                }
            }
        }
        match self.sampling {
            Sampling::Grid => s.push_str("sampling grid\n"),
            Sampling::Random { runs, seed } => {
                s.push_str(&format!("sampling random {runs} seed {seed}\n"));
            }
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_value_listed_twice_is_refused_in_every_list() {
        assert_eq!(first_repeat(&[1.0, 2.0, 1.0]), Some(&1.0));
        assert_eq!(first_repeat(&[1e-3, 0.001]), Some(&0.001), "equal numbers");
        assert_eq!(first_repeat::<f64>(&[1.0, 2.0, 3.0]), None);
        let e = parse_param("k=1000,1000").expect_err("twice");
        assert!(e.to_string().contains("`1000` is listed twice"), "{e}");
        let e = parse_param("k=5..5:3").expect_err("one value thrice");
        assert!(e.to_string().contains("LO = HI with N = 3"), "{e}");
        assert!(parse_param("k=5..5:1").is_ok());
        let plan = Plan {
            categories: vec![Category {
                name: "concept".into(),
                values: vec!["oleo".into(), "servo".into(), "oleo".into()],
            }],
            params: Vec::new(),
            sampling: Sampling::Grid,
        };
        let e = plan.validate().expect_err("twice");
        assert!(
            matches!(&e, SweepError::Repeated { category, value } if category == "concept" && value == "oleo"),
            "{e}"
        );
    }
    use crate::*;

    #[test]
    fn parse_params() {
        let p = parse_param("strut.coilover.stiffness_n_per_m=20000..60000:5").expect("ok");
        assert_eq!(p.axis.grid_len(), 5);
        assert_eq!(p.axis.grid_value(0), 20000.0);
        assert_eq!(p.axis.grid_value(2), 40000.0);
        assert_eq!(p.axis.grid_value(4), 60000.0);
        let p = parse_param("a.b=1,2.5,4").expect("ok");
        assert_eq!(p.axis, Axis::List(vec![1.0, 2.5, 4.0]));
        for bad in [
            "a.b=1..2:0",
            "a.b=1..2",
            "a.b",
            "a.b=x",
            "=1",
            "a.b=2..1:3",
            "a.b=1..2:1",
        ] {
            assert!(parse_param(bad).is_err(), "{bad}");
        }
        let e = parse_param("a.b=1..2:0").expect_err("no points");
        assert!(e.to_string().contains("no points"), "{e}");
    }

    /// Regressions found by the sweep grammar properties (tests/sweep_grammar_props.rs).
    #[test]
    fn a_range_stays_inside_its_ends_and_refusals_stay_short() {
        // The last grid point was LO + (HI − LO)·1 = 3.5e-46 for HI = 0: past HI, so a range
        // ending at a key's declared limit stepped outside it.
        let lo = -2.973146068157913e-30;
        let axis = Axis::Range { lo, hi: 0.0, n: 8 };
        assert_eq!(axis.grid_value(7), 0.0);
        for i in 0..8 {
            let v = axis.grid_value(i);
            assert!((lo..=0.0).contains(&v), "{i}: {v}");
        }
        // -1e308..1e308: HI − LO overflows; the points were ±inf and NaN.
        let wide = Axis::Range {
            lo: -1e308,
            hi: 1e308,
            n: 3,
        };
        assert_eq!(
            [wide.grid_value(0), wide.grid_value(1), wide.grid_value(2)],
            [-1e308, 0.0, 1e308]
        );
        assert_eq!(wide.random_value(0.5), 0.0);
        assert_eq!(wide.random_value(0.75), 0.5e308);
        // A NaN bound was accepted (and then failed every run).
        let e = Constraint::parse("max_stroke_m<=NaN").expect_err("NaN");
        assert!(e.to_string().contains("NaN"), "{e}");
        assert!(
            Constraint::parse("max_stroke_m<=inf").is_ok(),
            "an infinite bound is a bound"
        );
        // A 2 000-character token was quoted whole in the reason.
        let long = "0=".repeat(1_000);
        match parse_param(&format!("k={long}")).expect_err("not a number") {
            SweepError::BadParam { why, .. } => {
                assert!(why.chars().count() < 100, "{why}");
                assert!(why.contains("(2000 characters)"), "{why}");
            }
            other => panic!("{other}"),
        }
    }

    #[test]
    fn errors_name_the_thing_not_an_option() {
        let e = parse_param("a.b=x").expect_err("not a number");
        assert_eq!(
            e.to_string(),
            "sweep parameter `a.b=x`: `x` is not a number"
        );
        let e = Shard::parse("4/3").expect_err("beyond");
        assert_eq!(e.to_string(), "shard `4/3`: need 1 <= I <= N");
        let e = Constraint::parse("max_stroke_m=3").expect_err("no comparison");
        assert_eq!(
            e.to_string(),
            "constraint `max_stroke_m=3`: expected METRIC<=VALUE (or >=, <, >), e.g. max_stroke_m<=0.01"
        );
        let e = Constraint::parse("max_stroke_m<=x").expect_err("not a number");
        assert_eq!(
            e.to_string(),
            "constraint `max_stroke_m<=x`: `x` is not a number"
        );
        let plan = |runs| Plan {
            categories: vec![],
            params: vec![parse_param("x=0..1:1048576").expect("x")],
            sampling: runs,
        };
        let e = plan(Sampling::Random { runs: 0, seed: 1 })
            .validate()
            .expect_err("no runs");
        assert!(matches!(e, SweepError::NoRandomRuns), "{e:?}");
        assert_eq!(e.to_string(), "a random sweep needs at least 1 run");
        let mut big = plan(Sampling::Grid);
        big.params.push(parse_param("y=0..1:1048576").expect("y"));
        big.params.push(parse_param("z=0..1:2").expect("z"));
        let e = big.validate().expect_err("too many");
        assert!(
            matches!(e, SweepError::TooManyRuns { max: MAX_RUNS }),
            "{e:?}"
        );
        assert!(!e.to_string().contains("--"), "{e}");
    }

    #[test]
    fn grid_points_cover_the_product_in_order() {
        let plan = Plan {
            categories: vec![Category {
                name: "concept".into(),
                values: vec!["a".into(), "b".into()],
            }],
            params: vec![
                parse_param("x=0..1:2").expect("x"),
                parse_param("y=10,20,30").expect("y"),
            ],
            sampling: Sampling::Grid,
        };
        assert_eq!(plan.validate().expect("valid"), 12);
        let p = plan.point(0);
        assert_eq!(
            (p.categories.clone(), p.values.clone()),
            (vec![0], vec![0.0, 10.0])
        );
        let p = plan.point(5);
        assert_eq!(
            (p.categories.clone(), p.values.clone()),
            (vec![0], vec![1.0, 30.0])
        );
        let p = plan.point(7);
        assert_eq!(
            (p.categories.clone(), p.values.clone()),
            (vec![1], vec![0.0, 20.0])
        );
    }

    #[test]
    fn random_points_are_reproducible_in_range_and_uniform() {
        let plan = Plan {
            categories: vec![],
            params: vec![parse_param("x=2..4:2").expect("x")],
            sampling: Sampling::Random {
                runs: 20_000,
                seed: 7,
            },
        };
        let mut mean = 0.0;
        for i in 0..20_000 {
            let v = plan.point(i).values[0];
            assert!((2.0..4.0).contains(&v));
            assert_eq!(v, plan.point(i).values[0]);
            mean += v / 20_000.0;
        }
        // Uniform on [2, 4]: mean 3, standard error 0.577/√20000 = 0.004.
        assert!((mean - 3.0).abs() < 0.02, "{mean}");
        let other = Plan {
            sampling: Sampling::Random {
                runs: 20_000,
                seed: 8,
            },
            ..plan.clone()
        };
        assert_ne!(plan.point(3).values, other.point(3).values);
    }
}
