//! Why a bench programme cannot be played: the error of [`crate::programme`] and of
//! [`crate::drop::DropTest::check`], in a module of its own so that neither of the two
//! imports the other for it (the programme holds a drop test; the drop test's checks give this
//! error).

/// Why a programme cannot be played.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProgrammeError {
    /// A value outside what the programme can use.
    #[error("{what} = {value}: {why}")]
    Bad {
        /// Which value.
        what: &'static str,
        /// The value as given.
        value: String,
        /// What is allowed and why.
        why: String,
    },
}

/// A [`ProgrammeError::Bad`]: the value named, as given, and what is allowed.
pub(crate) fn bad(
    what: &'static str,
    value: impl core::fmt::Display,
    why: impl Into<String>,
) -> ProgrammeError {
    ProgrammeError::Bad {
        what,
        value: value.to_string(),
        why: why.into(),
    }
}
