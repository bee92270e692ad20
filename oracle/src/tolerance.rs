//! Tolerances: the checks a comparison must pass, as data that scenes carry.
//!
//! A [`Tolerance`] is a list of [`Check`]s, all of which must pass (like the comparison list of
//! a wgpu image test). In a scene's TOML file it is an array of tables named `tolerance`; every
//! entry has a `kind` and a `value` (the bound), and `flip-percentile` also a `percentile`:
//!
//! ```toml
//! [[tolerance]]
//! kind = "flip-mean"            # FLIP mean error        <= value (0..1)
//! value = 0.015
//!
//! [[tolerance]]
//! kind = "flip-percentile"      # FLIP weighted percentile <= value
//! percentile = 0.99             # 0..1, not 0..100
//! value = 0.1
//!
//! [[tolerance]]
//! kind = "max-diff"             # every channel's max |a - b| <= value (integer, 1/255 steps)
//! value = 2
//!
//! [[tolerance]]
//! kind = "mean-diff"            # every channel's mean |a - b| <= value (1/255 steps)
//! value = 0.5
//!
//! [[tolerance]]
//! kind = "coverage-mismatches"  # coverage mismatches <= value (integer)
//! value = 0
//!
//! [[tolerance]]
//! kind = "identical-fraction"   # fraction of identical pixels >= value (0..1)
//! value = 0.999
//! ```
//!
//! Unknown kinds or fields, a percentile outside 0..=1 and a negative or non-finite bound are
//! errors when the file is read. An empty list passes everything.

use std::fmt;

use serde::{Deserialize, Serialize};

/// One check of a comparison against a bound.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "CheckRepr", into = "CheckRepr")]
pub enum Check {
    /// FLIP mean error must be at most this (0..1; wgpu's examples use 0.015 or so).
    FlipMean(f32),
    /// The FLIP weighted `percentile` (0..=1) must be at most `threshold`.
    FlipPercentile {
        /// Which percentile, 0..=1 (0.99 = the 99th).
        percentile: f32,
        /// Its largest allowed FLIP error.
        threshold: f32,
    },
    /// Every channel's largest absolute difference must be at most this (1/255 steps).
    MaxDiff(u8),
    /// Every channel's mean absolute difference must be at most this (1/255 steps).
    MeanDiff(f32),
    /// The number of coverage mismatches must be at most this; fails when no coverage images
    /// were compared.
    CoverageMismatches(u64),
    /// The fraction of identical pixels must be at least this (0..=1).
    IdenticalFraction(f32),
}

impl Check {
    /// The kebab-case name used in TOML and JSON (`"flip-mean"`, ...).
    pub fn kind(&self) -> &'static str {
        match self {
            Self::FlipMean(_) => "flip-mean",
            Self::FlipPercentile { .. } => "flip-percentile",
            Self::MaxDiff(_) => "max-diff",
            Self::MeanDiff(_) => "mean-diff",
            Self::CoverageMismatches(_) => "coverage-mismatches",
            Self::IdenticalFraction(_) => "identical-fraction",
        }
    }

    /// The bound, widened to `f64` (exactly).
    pub fn allowed(&self) -> f64 {
        match *self {
            Self::FlipMean(v) | Self::MeanDiff(v) | Self::IdenticalFraction(v) => v as f64,
            Self::FlipPercentile { threshold, .. } => threshold as f64,
            Self::MaxDiff(v) => v as f64,
            Self::CoverageMismatches(v) => v as f64,
        }
    }

    /// Whether the measured value must be at least the bound (otherwise at most).
    pub fn is_minimum(&self) -> bool {
        matches!(self, Self::IdenticalFraction(_))
    }

    /// Whether `measured` passes; a value that could not be measured (`None`) fails.
    pub fn passes(&self, measured: Option<f64>) -> bool {
        match measured {
            Some(m) if self.is_minimum() => m >= self.allowed(),
            Some(m) => m <= self.allowed(),
            None => false,
        }
    }
}

impl fmt::Display for Check {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::FlipPercentile { percentile, .. } => write!(f, "flip-p{}", percentile * 100.0),
            other => f.write_str(other.kind()),
        }
    }
}

/// The serde shape of a [`Check`]: `{ kind, value }`, plus `percentile` for
/// `flip-percentile`.
#[derive(Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
enum CheckRepr {
    FlipMean { value: f32 },
    FlipPercentile { percentile: f32, value: f32 },
    MaxDiff { value: u8 },
    MeanDiff { value: f32 },
    CoverageMismatches { value: u64 },
    IdenticalFraction { value: f32 },
}

impl From<Check> for CheckRepr {
    fn from(c: Check) -> Self {
        match c {
            Check::FlipMean(value) => Self::FlipMean { value },
            Check::FlipPercentile { percentile, threshold } => Self::FlipPercentile {
                percentile,
                value: threshold,
            },
            Check::MaxDiff(value) => Self::MaxDiff { value },
            Check::MeanDiff(value) => Self::MeanDiff { value },
            Check::CoverageMismatches(value) => Self::CoverageMismatches { value },
            Check::IdenticalFraction(value) => Self::IdenticalFraction { value },
        }
    }
}

impl TryFrom<CheckRepr> for Check {
    type Error = String;

    fn try_from(r: CheckRepr) -> Result<Self, String> {
        let bound = |v: f32| {
            if v.is_finite() && v >= 0.0 {
                Ok(v)
            } else {
                Err(format!("bad bound {v}"))
            }
        };
        Ok(match r {
            CheckRepr::FlipMean { value } => Self::FlipMean(bound(value)?),
            CheckRepr::FlipPercentile { percentile, value } => {
                if !(0.0..=1.0).contains(&percentile) {
                    return Err(format!("percentile {percentile} is not in 0..=1"));
                }
                Self::FlipPercentile {
                    percentile,
                    threshold: bound(value)?,
                }
            }
            CheckRepr::MaxDiff { value } => Self::MaxDiff(value),
            CheckRepr::MeanDiff { value } => Self::MeanDiff(bound(value)?),
            CheckRepr::CoverageMismatches { value } => Self::CoverageMismatches(value),
            CheckRepr::IdenticalFraction { value } => Self::IdenticalFraction(bound(value)?),
        })
    }
}

/// All the checks a comparison must pass. Serialises as a plain list of [`Check`]s, so a scene
/// struct with a field `tolerance: Tolerance` reads `[[tolerance]]` tables.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Tolerance {
    /// The checks, evaluated in this order.
    pub checks: Vec<Check>,
}

impl Tolerance {
    /// A tolerance made of `checks`.
    pub fn new(checks: Vec<Check>) -> Self {
        Self { checks }
    }

    /// Bit-exact colour: `MaxDiff(0)`.
    pub fn exact() -> Self {
        Self::new(vec![Check::MaxDiff(0)])
    }
}

/// The outcome of one [`Check`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CheckResult {
    /// The check, in its TOML shape (`{"kind": ..., "value": ...}`).
    pub check: Check,
    /// What was measured; `null` when it could not be (coverage without coverage images).
    pub measured: Option<f64>,
    /// The bound, as in the check.
    pub allowed: f64,
    /// Whether `measured` is within `allowed` (`>=` for `identical-fraction`, else `<=`).
    pub passed: bool,
}

/// The outcome of a whole [`Tolerance`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Verdict {
    /// Whether every check passed (true for an empty tolerance).
    pub passed: bool,
    /// Each check's outcome, in the tolerance's order.
    pub checks: Vec<CheckResult>,
}

impl Verdict {
    /// Evaluates `tolerance`; `measure` gives the measured value of a check, `None` if unknown.
    pub(crate) fn evaluate(tolerance: &Tolerance, mut measure: impl FnMut(&Check) -> Option<f64>) -> Self {
        let checks: Vec<CheckResult> = tolerance
            .checks
            .iter()
            .map(|check| {
                let measured = measure(check);
                CheckResult {
                    check: *check,
                    measured,
                    allowed: check.allowed(),
                    passed: check.passes(measured),
                }
            })
            .collect();
        Self {
            passed: checks.iter().all(|c| c.passed),
            checks,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_shape_of_a_check() {
        let c = Check::FlipPercentile {
            percentile: 0.5,
            threshold: 0.25,
        };
        let json = serde_json::to_string(&c).unwrap();
        assert_eq!(json, r#"{"kind":"flip-percentile","percentile":0.5,"value":0.25}"#);
        assert_eq!(serde_json::from_str::<Check>(&json).unwrap(), c);
    }

    #[test]
    fn bad_checks_are_rejected() {
        for bad in [
            r#"{"kind":"flip-mean","value":-1}"#,
            r#"{"kind":"flip-percentile","percentile":99,"value":0.1}"#,
            r#"{"kind":"flip-mean","value":0.1,"extra":1}"#,
            r#"{"kind":"nope","value":1}"#,
            r#"{"kind":"max-diff","value":256}"#,
        ] {
            assert!(serde_json::from_str::<Check>(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn unmeasured_fails() {
        assert!(!Check::CoverageMismatches(10).passes(None));
        assert!(Verdict::evaluate(&Tolerance::default(), |_| None).passed);
    }
}
