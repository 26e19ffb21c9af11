//! Sharding: a [`Shard`] is a contiguous slice of the run indices, so that the shard files
//! of one sweep concatenate in run order and [`crate::merge()`] can check that they tile it.

use crate::SweepError;
use std::ops::Range;

/// One slice of a sweep: shard `index` (0-based) of `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// 0-based shard number.
    pub index: u64,
    /// Number of shards.
    pub count: u64,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Parse `I/N`, 1-based (`1/4` … `4/4`).
    pub fn parse(arg: &str) -> Result<Self, SweepError> {
        let bad = |why: &str| SweepError::BadShard {
            arg: arg.to_string(),
            why: why.to_string(),
        };
        let (i, n) = arg
            .split_once('/')
            .ok_or_else(|| bad("expected I/N with 1 <= I <= N, e.g. 2/8"))?;
        let i: u64 = i
            .trim()
            .parse()
            .map_err(|_| bad("I is not a whole number"))?;
        let n: u64 = n
            .trim()
            .parse()
            .map_err(|_| bad("N is not a whole number"))?;
        if n == 0 || i == 0 || i > n {
            return Err(bad("need 1 <= I <= N"));
        }
        Ok(Shard {
            index: i - 1,
            count: n,
        })
    }

    /// The run indices of this shard out of `total`: a contiguous slice.
    pub fn range(&self, total: u64) -> Range<u64> {
        let t = u128::from(total);
        let c = u128::from(self.count.max(1));
        let a = t * u128::from(self.index) / c;
        let b = t * u128::from(self.index + 1) / c;
        (a as u64)..(b as u64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_tile_the_runs() {
        assert!(Shard::parse("0/4").is_err() && Shard::parse("5/4").is_err());
        assert!(Shard::parse("x").is_err());
        let total = 103;
        let mut next = 0;
        for i in 1..=7 {
            let r = Shard::parse(&format!("{i}/7")).expect("shard").range(total);
            assert_eq!(r.start, next);
            next = r.end;
        }
        assert_eq!(next, total);
    }
}
