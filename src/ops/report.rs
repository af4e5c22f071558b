//! The words every operation's report uses: whether something was done, why not (a stable
//! code), and the tool's version.

use serde::Serialize;

/// The tool's version, as written into reports.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// Whether a channel was baked.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Resampled and written.
    Baked,
    /// Left exactly as it was; see the reason.
    Skipped,
    /// Re-timed by the warp of a baked node it moves with (see `retimed_by`).
    Retimed,
}

/// Why a channel was left alone, as a stable code (the message says it in words).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Reason {
    /// Not a translation channel (rotation, scale, weights or another pointer).
    NotTranslation,
    /// Excluded by `--animation` / `--node`.
    Filtered,
    /// The translation of a skin joint: part of a skeleton's pose, not reparameterized unless
    /// `--node` names the joint.
    SkinJoint,
    /// STEP interpolation.
    Step,
    /// One key only.
    SingleKey,
    /// The path has zero length.
    ZeroLength,
    /// The path spans only `f32` rounding noise.
    BelowPrecision,
    /// The motion takes no time.
    ZeroDuration,
    /// The requested duration does not fit `f32` time.
    DurationOutOfRange,
    /// A resampled value or tangent does not fit `f32`.
    OutOfRange,
    /// The output would need more keys than one channel may have.
    TooManyKeys,
    /// The path's length overflows: coordinates too large to measure it.
    LengthOverflow,
    /// The motion lasts less than 1e-3 of a frame: its keys would collapse into one.
    Collapsed,
    /// Two corners of the path would be reached at one `f32` time: one would be cut.
    CornersCollide,
}

impl Reason {
    /// The code, as reports write it (`below-precision`).
    pub fn code(self) -> &'static str {
        match self {
            Reason::NotTranslation => "not-translation",
            Reason::Filtered => "filtered",
            Reason::SkinJoint => "skin-joint",
            Reason::Step => "step",
            Reason::SingleKey => "single-key",
            Reason::ZeroLength => "zero-length",
            Reason::BelowPrecision => "below-precision",
            Reason::ZeroDuration => "zero-duration",
            Reason::DurationOutOfRange => "duration-out-of-range",
            Reason::OutOfRange => "out-of-range",
            Reason::TooManyKeys => "too-many-keys",
            Reason::LengthOverflow => "length-overflow",
            Reason::Collapsed => "collapsed",
            Reason::CornersCollide => "corners-collide",
        }
    }

    /// Whether a channel skipped for this reason was a candidate at all: not for a channel
    /// that is no motion path (rotation, scale, weights) or one the filters left out.
    pub fn is_of_a_candidate(self) -> bool {
        !matches!(self, Reason::NotTranslation | Reason::Filtered)
    }
}

impl From<crate::math::reparam::Skip> for Reason {
    fn from(skip: crate::math::reparam::Skip) -> Self {
        use crate::math::reparam::Skip;
        match skip {
            Skip::Step => Reason::Step,
            Skip::SingleKey => Reason::SingleKey,
            Skip::ZeroLength => Reason::ZeroLength,
            Skip::BelowPrecision => Reason::BelowPrecision,
            Skip::ZeroDuration => Reason::ZeroDuration,
            Skip::DurationOutOfRange => Reason::DurationOutOfRange,
            Skip::TooManyKeys | Skip::ToleranceTooFine => Reason::TooManyKeys,
            Skip::OutOfRange => Reason::OutOfRange,
            Skip::LengthOverflow => Reason::LengthOverflow,
            Skip::Collapsed => Reason::Collapsed,
            Skip::CornersCollide => Reason::CornersCollide,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_what_reports_write() {
        for r in [
            Reason::NotTranslation,
            Reason::Filtered,
            Reason::Step,
            Reason::SingleKey,
            Reason::ZeroLength,
            Reason::BelowPrecision,
            Reason::ZeroDuration,
            Reason::DurationOutOfRange,
            Reason::OutOfRange,
            Reason::TooManyKeys,
            Reason::LengthOverflow,
            Reason::Collapsed,
            Reason::CornersCollide,
        ] {
            assert_eq!(serde_json::to_value(r).unwrap(), r.code());
        }
    }
}
