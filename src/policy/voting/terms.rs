//! Which terms of Eq. 1 the vote multiplies (named as in the paper's Fig. 4), and how ties are
//! broken.

use crate::domain::UnknownName;
use std::fmt;
use std::str::FromStr;

/// Which terms of Eq. 1 the vote multiplies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Terms {
    /// Term 1, P(s|R,F): every attempt with the grasp (the paper's `G`).
    pub g: bool,
    /// Term 2, P(s|R,F,Sh): attempts on object types of the object's shape (`Sh`).
    pub sh: bool,
    /// Term 3, P(s|R,F,Sz): attempts on object types of the object's size (`Sz`).
    pub sz: bool,
    /// Term 4, P(s|R,F,Sh,Sz): attempts on object types of both (`ShSz`).
    pub shsz: bool,
}

/// The terms' names, in Eq. 1's order.
pub(super) const TERM_NAMES: [&str; 4] = ["G", "Sh", "Sz", "ShSz"];

impl Terms {
    /// All four terms, Eq. 1 as written (the paper's best, `G+Sh+Sz+ShSz`).
    pub const EQ1: Terms = Terms {
        g: true,
        sh: true,
        sz: true,
        shsz: true,
    };

    /// The 15 non-empty sets: by size, then in Eq. 1's order (`G`, `Sh`, …, `G+Sh+Sz+ShSz`).
    pub const ALL: [Terms; 15] = {
        let mut all = [Terms::EQ1; 15];
        let mut i = 0;
        let mut size = 1;
        while size <= 4 {
            // Bit 3 is G … bit 0 is ShSz, so counting down lists each size in Eq. 1's order.
            let mut bits: u32 = 15;
            while bits > 0 {
                if bits.count_ones() == size {
                    all[i] = Terms {
                        g: bits & 8 != 0,
                        sh: bits & 4 != 0,
                        sz: bits & 2 != 0,
                        shsz: bits & 1 != 0,
                    };
                    i += 1;
                }
                bits -= 1;
            }
            size += 1;
        }
        all
    };

    /// The flags in Eq. 1's order: G, Sh, Sz, ShSz.
    pub fn flags(self) -> [bool; 4] {
        [self.g, self.sh, self.sz, self.shsz]
    }
}

impl Default for Terms {
    /// All four terms: Eq. 1 as written.
    fn default() -> Self {
        Terms::EQ1
    }
}

impl fmt::Display for Terms {
    /// The canonical name: the terms in use in Eq. 1's order, joined with `+` (`G+Sz`).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names: Vec<&str> = TERM_NAMES
            .iter()
            .zip(self.flags())
            .filter(|(_, used)| *used)
            .map(|(name, _)| *name)
            .collect();
        f.write_str(&names.join("+"))
    }
}

impl FromStr for Terms {
    type Err = UnknownName;

    /// A `+`-joined set of `G`, `Sh`, `Sz`, `ShSz`, in any order and case; each at most once.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let unknown = || {
            let names: Vec<String> = Terms::ALL.iter().map(Terms::to_string).collect();
            UnknownName::new("terms", s, names.iter().map(String::as_str))
        };
        let mut flags = [false; 4];
        for part in s.split('+') {
            let index = TERM_NAMES
                .iter()
                .position(|name| name.eq_ignore_ascii_case(part.trim()))
                .ok_or_else(unknown)?;
            if flags[index] {
                return Err(unknown());
            }
            flags[index] = true;
        }
        let [g, sh, sz, shsz] = flags;
        Ok(Terms { g, sh, sz, shsz })
    }
}

/// How to choose among grasps of equal V.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Ties {
    /// Uniformly at random among them (the paper does not say; this does not favour any grasp).
    #[default]
    Random,
    /// The first in the design's grasp order (region-major, bottom to above, then none to large).
    First,
}

impl Ties {
    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Ties::Random => "random",
            Ties::First => "first",
        }
    }
}

impl fmt::Display for Ties {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Ties {
    type Err = UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        [Ties::Random, Ties::First]
            .into_iter()
            .find(|t| t.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| UnknownName::new("ties", s, ["random", "first"]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn terms(name: &str) -> Terms {
        name.parse().unwrap()
    }

    #[test]
    fn all_fifteen_term_sets_parse_and_print_canonically() {
        let names: Vec<String> = Terms::ALL.iter().map(Terms::to_string).collect();
        assert_eq!(
            names,
            [
                "G",
                "Sh",
                "Sz",
                "ShSz",
                "G+Sh",
                "G+Sz",
                "G+ShSz",
                "Sh+Sz",
                "Sh+ShSz",
                "Sz+ShSz",
                "G+Sh+Sz",
                "G+Sh+ShSz",
                "G+Sz+ShSz",
                "Sh+Sz+ShSz",
                "G+Sh+Sz+ShSz"
            ]
        );
        for (terms, name) in Terms::ALL.iter().zip(&names) {
            assert_eq!(name.parse::<Terms>().unwrap(), *terms);
            assert_eq!(name.to_lowercase().parse::<Terms>().unwrap(), *terms);
        }
        assert_eq!(terms("shsz+Sz+g+SH"), Terms::EQ1);
        assert_eq!(terms(" Sz + G ").to_string(), "G+Sz");
        assert_eq!(Terms::default(), Terms::EQ1);
    }

    #[test]
    fn bad_term_sets_list_the_valid_names() {
        for bad in ["", "G+", "G+G", "Sx", "G+Sh+Sz+ShSz+G", "all"] {
            let error = bad.parse::<Terms>().unwrap_err();
            let text = error.to_string();
            assert!(text.contains(&format!("unknown terms '{bad}'")), "{text}");
            assert!(
                text.contains("expected one of G, Sh, Sz, ShSz, G+Sh,")
                    && text.contains("G+Sh+Sz+ShSz"),
                "{text}"
            );
        }
        let error = "G+Sh+Sx".parse::<Terms>().unwrap_err();
        assert_eq!(error.suggestion.as_deref(), Some("G+Sh+Sz"));
        assert_eq!("First".parse::<Ties>().unwrap(), Ties::First);
        assert!("coin".parse::<Ties>().is_err());
    }
}
