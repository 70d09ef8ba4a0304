//! The settings of a run that the library checks, as it names them in messages, and the error of
//! a value outside what its setting may be. The command line maps each setting to its flag.

/// A setting of a run that the library checks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Setting {
    /// The noise level of the world (0 to 3).
    NoiseLevel,
    /// Noisy episodes simulated per object and grasp.
    Episodes,
    /// The start time of a run, from the environment (reproducible builds' convention).
    SourceDateEpoch,
    /// The seed of a run's random draws.
    Seed,
}

impl Setting {
    /// The setting's name in the library's messages.
    pub fn name(self) -> &'static str {
        match self {
            Setting::NoiseLevel => "noise level",
            Setting::Episodes => "episodes per grasp",
            Setting::SourceDateEpoch => "SOURCE_DATE_EPOCH",
            Setting::Seed => "seed",
        }
    }
}

/// A setting's value is outside what it may be (bad input). The message names the setting as the
/// library knows it ("noise level"); the command line names its flag instead.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{} {value}: expected {expected}", setting.name())]
pub struct BadValue {
    /// Which setting.
    pub setting: Setting,
    /// The value given, as given.
    pub value: String,
    /// What it may be.
    pub expected: String,
}
