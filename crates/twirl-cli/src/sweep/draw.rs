//! [`Draw`]: how a swept field takes its values, a grid (`values`, `switch`) or a random
//! draw (`uniform`, `normal` truncated at bounds), and the bins its results are summarised
//! in.

use std::fmt;

use rand::{Rng, RngExt};
use rand_distr::{Distribution, Normal, Uniform};
use toml::Value;

/// The smallest share of the normal's mass the bounds of a truncated normal may hold: the
/// draw rejects values outside them, so a thinner slice would make it slow.
pub const MIN_NORMAL_MASS: f64 = 1e-3;

/// How many bins a continuous draw's results are summarised in.
pub const BINS: usize = 5;

/// How one swept field takes its values.
#[derive(Debug, Clone, PartialEq)]
pub enum Draw {
    /// Each value in turn: a grid axis.
    Values(Vec<Value>),
    /// An optional table absent, then present with its defaults: a grid axis of two.
    Switch,
    /// Uniform in [low, high).
    Uniform {
        /// The lower bound.
        low: f64,
        /// The upper bound.
        high: f64,
    },
    /// Uniform over the integers low..=high.
    UniformInteger {
        /// The smallest value.
        low: i64,
        /// The largest value.
        high: i64,
    },
    /// Normal, redrawn until it falls in [min, max].
    Normal {
        /// The mean.
        mean: f64,
        /// The standard deviation (> 0).
        sd: f64,
        /// The lower bound.
        min: f64,
        /// The upper bound.
        max: f64,
    },
}

/// One bin of a summary: the values that fall in it, by its label.
#[derive(Debug, Clone, PartialEq)]
pub enum Bin {
    /// One grid value, as written in the CSV.
    Exact(String),
    /// A range of a continuous draw, [low, high) (the last bin closed).
    Range {
        /// The lower edge.
        low: f64,
        /// The upper edge.
        high: f64,
    },
}

impl fmt::Display for Bin {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Exact(v) => f.write_str(v),
            Self::Range { low, high } => write!(f, "{}..{}", short(*low), short(*high)),
        }
    }
}

/// A bin edge in 4 significant digits: the bins are for reading, the CSV keeps the values.
fn short(x: f64) -> String {
    let s = format!("{x:.4e}");
    s.parse::<f64>().map_or(s, |v| v.to_string())
}

/// Standard normal CDF, by erf.
fn phi(x: f64) -> f64 {
    0.5 * (1.0 + libm::erf(x / std::f64::consts::SQRT_2))
}

impl Draw {
    /// Checks the draw's parameters; the error says what is wrong with which.
    pub fn check(&self) -> Result<(), String> {
        let finite = |name: &str, x: f64| {
            if x.is_finite() {
                Ok(())
            } else {
                Err(format!("{name} = {x}: must be finite"))
            }
        };
        match *self {
            Self::Values(ref values) if values.is_empty() => {
                Err("values = []: an empty list (give at least one value)".into())
            }
            Self::Values(_) | Self::Switch => Ok(()),
            Self::Uniform { low, high } => {
                finite("uniform's low", low)?;
                finite("uniform's high", high)?;
                if low < high {
                    Ok(())
                } else {
                    Err(format!(
                        "uniform = [{low}, {high}]: an empty range (low must be below high)"
                    ))
                }
            }
            Self::UniformInteger { low, high } => {
                if low <= high {
                    Ok(())
                } else {
                    Err(format!(
                        "uniform = [{low}, {high}]: an empty range (low must not exceed high)"
                    ))
                }
            }
            Self::Normal { mean, sd, min, max } => {
                for (name, x) in [("mean", mean), ("sd", sd), ("min", min), ("max", max)] {
                    finite(&format!("normal's {name}"), x)?;
                }
                if sd <= 0.0 {
                    return Err(format!("normal's sd = {sd}: must be > 0"));
                }
                if min >= max {
                    return Err(format!(
                        "normal's min = {min}, max = {max}: an empty range (min must be below max)"
                    ));
                }
                let mass = phi((max - mean) / sd) - phi((min - mean) / sd);
                if mass < MIN_NORMAL_MASS {
                    return Err(format!(
                        "normal = {{ mean = {mean}, sd = {sd}, min = {min}, max = {max} }}: the \
                         bounds hold {mass:.1e} of the normal's mass, under {MIN_NORMAL_MASS} \
                         (move them toward the mean)"
                    ));
                }
                Ok(())
            }
        }
    }

    /// The grid values of a grid axis (`None` for a random draw); a switch's are `false`
    /// then `true`.
    pub fn grid(&self) -> Option<Vec<Value>> {
        match self {
            Self::Values(values) => Some(values.clone()),
            Self::Switch => Some(vec![Value::Boolean(false), Value::Boolean(true)]),
            _ => None,
        }
    }

    /// One random value (only for a random draw; a grid axis gives `None`).
    pub fn sample(&self, rng: &mut impl Rng) -> Option<Value> {
        match *self {
            Self::Values(_) | Self::Switch => None,
            Self::Uniform { low, high } => {
                let uniform = Uniform::new(low, high).ok()?;
                Some(Value::Float(uniform.sample(rng)))
            }
            Self::UniformInteger { low, high } => {
                Some(Value::Integer(rng.random_range(low..=high)))
            }
            Self::Normal { mean, sd, min, max } => {
                let normal = Normal::new(mean, sd).ok()?;
                // check() bounds the expected tries at 1 / MIN_NORMAL_MASS.
                loop {
                    let x = normal.sample(rng);
                    if (min..=max).contains(&x) {
                        return Some(Value::Float(x));
                    }
                }
            }
        }
    }

    /// The bins of the summary: each grid value, the integers of a small integer range, or
    /// [`BINS`] equal ranges of a continuous draw.
    pub fn bins(&self) -> Vec<Bin> {
        let ranges = |low: f64, high: f64| {
            let width = (high - low) / BINS as f64;
            (0..BINS)
                .map(|i| Bin::Range {
                    low: low + width * i as f64,
                    high: if i + 1 == BINS {
                        high
                    } else {
                        low + width * (i + 1) as f64
                    },
                })
                .collect()
        };
        match *self {
            Self::Values(_) | Self::Switch => self
                .grid()
                .unwrap_or_default()
                .iter()
                .map(|v| Bin::Exact(cell(v)))
                .collect(),
            Self::UniformInteger { low, high } if high - low < 2 * BINS as i64 => {
                (low..=high).map(|v| Bin::Exact(v.to_string())).collect()
            }
            Self::UniformInteger { low, high } => ranges(low as f64, high as f64),
            Self::Uniform { low, high } => ranges(low, high),
            Self::Normal { min, max, .. } => ranges(min, max),
        }
    }
}

impl Bin {
    /// Whether the CSV cell `value` falls in this bin (`last`: the upper edge counts).
    pub fn holds(&self, value: &str, last: bool) -> bool {
        match self {
            Self::Exact(v) => v == value,
            Self::Range { low, high } => value
                .parse::<f64>()
                .is_ok_and(|x| x >= *low && (x < *high || (last && x <= *high))),
        }
    }
}

/// A value as one CSV cell: a string bare, anything else as TOML writes it.
pub fn cell(value: &Value) -> String {
    match value {
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;
    use rand::rngs::Xoshiro256PlusPlus;

    use super::*;

    #[test]
    fn empty_and_thin_ranges_are_refused() {
        let e = Draw::Uniform {
            low: 0.7,
            high: 0.3,
        }
        .check()
        .unwrap_err();
        assert!(e.starts_with("uniform = [0.7, 0.3]: an empty range"), "{e}");
        assert!(Draw::Values(vec![]).check().is_err());
        let thin = Draw::Normal {
            mean: 0.0,
            sd: 1.0,
            min: 5.0,
            max: 6.0,
        };
        assert!(thin.check().unwrap_err().contains("of the normal's mass"));
        let e = Draw::Normal {
            mean: 0.0,
            sd: 0.0,
            min: -1.0,
            max: 1.0,
        }
        .check()
        .unwrap_err();
        assert_eq!(e, "normal's sd = 0: must be > 0");
    }

    #[test]
    fn draws_stay_in_their_bounds_and_repeat_from_the_seed() {
        let normal = Draw::Normal {
            mean: 0.005,
            sd: 0.001,
            min: 0.0045,
            max: 0.008,
        };
        normal.check().unwrap();
        let draws = |seed| {
            let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
            (0..2000)
                .map(|_| normal.sample(&mut rng).unwrap().as_float().unwrap())
                .collect::<Vec<_>>()
        };
        let a = draws(7);
        assert_eq!(a, draws(7));
        assert_ne!(a, draws(8));
        assert!(a.iter().all(|x| (0.0045..=0.008).contains(x)));
        // Cut at -0.5 and +3 sd, the mean moves up by sd (phi(-0.5) - phi(3)) /
        // (Phi(3) - Phi(-0.5)) = 0.504 sd.
        let mean = a.iter().sum::<f64>() / a.len() as f64;
        assert!((mean - 0.005504).abs() < 1e-4, "{mean}");
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
        let ints = Draw::UniformInteger { low: 1, high: 3 };
        let seen: Vec<i64> = (0..200)
            .map(|_| ints.sample(&mut rng).unwrap().as_integer().unwrap())
            .collect();
        assert!((1..=3).all(|v| seen.contains(&v)));
        assert!(seen.iter().all(|v| (1..=3).contains(v)));
    }

    #[test]
    fn bins_cover_a_continuous_range_and_name_grid_values() {
        let bins = Draw::Uniform {
            low: 0.0,
            high: 1.0,
        }
        .bins();
        assert_eq!(bins.len(), BINS);
        assert!(bins[0].holds("0", false) && !bins[0].holds("0.2", false));
        assert!(bins[BINS - 1].holds("1", true));
        assert_eq!(bins[1].to_string(), "0.2..0.4");
        let grid = Draw::Values(vec![Value::String("paper".into()), Value::Float(0.5)]).bins();
        assert_eq!(grid[0], Bin::Exact("paper".into()));
        assert!(grid[1].holds("0.5", false));
        assert_eq!(
            Draw::Switch.grid().unwrap(),
            [Value::Boolean(false), Value::Boolean(true)]
        );
    }
}
