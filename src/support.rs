//! End supports of the beam: which of the end's deflection `W` (m) and section rotation
//! `φ` (rad) are held at zero.
//!
//! | support   | `W` | `φ` | natural condition (the other one)           |
//! |-----------|-----|-----|---------------------------------------------|
//! | clamped   | 0   | 0   | —                                           |
//! | pinned    | 0   | free| bending moment `EI φ′ = 0`                   |
//! | sliding   | free| 0   | shear force `kGA (W′ + φ) = 0`               |
//! | free      | free| free| moment and shear force zero                 |
//!
//! For Euler–Bernoulli (`φ = −W′`) "sliding" holds the slope `W′` at zero (a guided end).
//! The paper's beam is clamped at `x = 0` and free at `x = L`.

use serde::{Deserialize, Serialize};

/// How one end of the beam is held.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Support {
    /// `W = 0`, `φ = 0`.
    Clamped,
    /// `W = 0`; `φ` free.
    Pinned,
    /// `φ = 0` (Euler–Bernoulli: `W′ = 0`); `W` free.
    Sliding,
    /// Nothing held.
    Free,
}

impl Support {
    /// All four, in the order of the case file's documentation.
    pub const ALL: [Support; 4] = [
        Support::Clamped,
        Support::Pinned,
        Support::Free,
        Support::Sliding,
    ];

    /// The case-file spelling.
    pub fn key(self) -> &'static str {
        match self {
            Support::Clamped => "clamped",
            Support::Pinned => "pinned",
            Support::Sliding => "sliding",
            Support::Free => "free",
        }
    }

    /// Whether the end's deflection `W` is held at zero.
    pub fn holds_deflection(self) -> bool {
        matches!(self, Support::Clamped | Support::Pinned)
    }

    /// Whether the end's rotation `φ` is held at zero.
    pub fn holds_rotation(self) -> bool {
        matches!(self, Support::Clamped | Support::Sliding)
    }
}

impl std::fmt::Display for Support {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.key())
    }
}
