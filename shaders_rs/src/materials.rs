//! The lecture's table of refractive indices, as named materials that can be looked up by name.

use core::fmt;
use core::str::FromStr;

/// A transparent medium and its index of refraction (sodium D line, as in the lecture's table).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// The name as the table writes it (lower case).
    pub name: &'static str,
    /// The index of refraction `n`.
    pub index: f32,
}

/// Vacuum, `n = 1` by definition.
pub const VACUUM: Material = Material {
    name: "vacuum",
    index: 1.0,
};
/// Air at 20 °C, `n = 1.0003`.
pub const AIR: Material = Material {
    name: "air",
    index: 1.0003,
};
/// Water, `n = 1.33`.
pub const WATER: Material = Material {
    name: "water",
    index: 1.33,
};
/// Fused quartz, `n = 1.46`.
pub const FUSED_QUARTZ: Material = Material {
    name: "fused quartz",
    index: 1.46,
};
/// Crown glass, `n = 1.52`: the default material of the shaders.
pub const CROWN_GLASS: Material = Material {
    name: "crown glass",
    index: 1.52,
};
/// Dense flint glass, `n = 1.66`.
pub const DENSE_FLINT_GLASS: Material = Material {
    name: "dense flint glass",
    index: 1.66,
};

/// The whole table, in the lecture's order (increasing index).
pub const MATERIALS: [Material; 6] = [VACUUM, AIR, WATER, FUSED_QUARTZ, CROWN_GLASS, DENSE_FLINT_GLASS];

impl Material {
    /// The material named `name`, ignoring case, and treating `-`, `_` and runs of spaces alike
    /// (`"Crown-Glass"`, `"crown_glass"` and `"crown glass"` all find crown glass).
    pub fn by_name(name: &str) -> Result<Material, UnknownMaterial> {
        let wanted = canonical(name);
        MATERIALS
            .into_iter()
            .find(|m| m.name == wanted)
            .ok_or_else(|| UnknownMaterial { name: name.to_owned() })
    }
}

impl FromStr for Material {
    type Err = UnknownMaterial;

    /// [`Material::by_name`].
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Material::by_name(s)
    }
}

/// `name` in lower case with `-`, `_` and whitespace runs turned into single spaces.
fn canonical(name: &str) -> String {
    name.to_lowercase()
        .split(|c: char| c == '-' || c == '_' || c.is_whitespace())
        .filter(|word| !word.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
}

/// A material name not in the table.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownMaterial {
    /// The name that was asked for.
    pub name: String,
}

impl fmt::Display for UnknownMaterial {
    /// `unknown material "x" (known: vacuum, air, ...)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "unknown material {:?} (known: ", self.name)?;
        for (k, m) in MATERIALS.iter().enumerate() {
            let separator = if k == 0 { "" } else { ", " };
            write!(f, "{separator}{}", m.name)?;
        }
        write!(f, ")")
    }
}

impl std::error::Error for UnknownMaterial {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lookup_ignores_case_and_separators() {
        for name in ["crown glass", "Crown-Glass", "CROWN_GLASS", "  crown   glass "] {
            assert_eq!(Material::by_name(name), Ok(CROWN_GLASS), "{name}");
        }
        assert_eq!("dense-flint-glass".parse(), Ok(DENSE_FLINT_GLASS));
        assert_eq!(Material::by_name("water").unwrap().index, 1.33);
    }

    #[test]
    fn unknown_names_list_the_known_ones() {
        let err = Material::by_name("diamond").unwrap_err();
        let text = err.to_string();
        assert!(text.contains("\"diamond\""), "{text}");
        for m in MATERIALS {
            assert!(text.contains(m.name), "{text}");
        }
    }
}
