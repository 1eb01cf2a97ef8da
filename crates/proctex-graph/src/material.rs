//! Material roles: which graph output stands for which map of a physically based material.
//!
//! A document may bind roles to its outputs in one table:
//!
//! ```toml
//! [material]
//! base_color = "paint"      # a colour output
//! roughness = "rough"       # a scalar output, perceptual roughness in [0, 1]
//! metallic = "metal"
//! ```
//!
//! A role the table does not bind falls back to the output of the role's own name (and
//! `base_color` to an output `color`, then to the first colour output), so a document
//! without the table bakes by its output names.
//!
//! | role | kind | meaning |
//! | --- | --- | --- |
//! | `base_color` | colour | the albedo (glTF `baseColorTexture`) |
//! | `height` | scalar | the displacement; its display range maps to `[0, 1]` |
//! | `kd`, `ks` | scalar | the Phong diffuse and specular weights |
//! | `h` | scalar | the Phong exponent, from which roughness derives |
//! | `roughness` | scalar | perceptual roughness `r ∈ [0, 1]` (microfacet `α = r²`) |
//! | `metallic` | scalar | metalness in `[0, 1]` |
//! | `occlusion` | scalar | ambient occlusion in `[0, 1]` (1: unoccluded) |
//! | `emissive` | colour | emitted radiance (glTF `emissiveTexture`) |
//! | `clearcoat` | scalar | clear-coat layer strength (`KHR_materials_clearcoat`) |
//! | `transmission` | scalar | transmitted fraction (`KHR_materials_transmission`) |

use crate::error::Span;
use crate::registry::ValueType;

/// A role an output can play in a material.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Role {
    /// The albedo.
    BaseColor,
    /// The height (displacement) field.
    Height,
    /// The Phong diffuse weight.
    Kd,
    /// The Phong specular weight.
    Ks,
    /// The Phong exponent.
    H,
    /// Perceptual roughness.
    Roughness,
    /// Metalness.
    Metallic,
    /// Ambient occlusion.
    Occlusion,
    /// Emitted colour.
    Emissive,
    /// Clear-coat strength.
    Clearcoat,
    /// Transmitted fraction.
    Transmission,
}

impl Role {
    /// Every role, in table order.
    pub const ALL: [Role; 11] = [
        Role::BaseColor,
        Role::Height,
        Role::Kd,
        Role::Ks,
        Role::H,
        Role::Roughness,
        Role::Metallic,
        Role::Occlusion,
        Role::Emissive,
        Role::Clearcoat,
        Role::Transmission,
    ];

    /// The role's key in the `[material]` table.
    #[must_use]
    pub fn key(self) -> &'static str {
        match self {
            Role::BaseColor => "base_color",
            Role::Height => "height",
            Role::Kd => "kd",
            Role::Ks => "ks",
            Role::H => "h",
            Role::Roughness => "roughness",
            Role::Metallic => "metallic",
            Role::Occlusion => "occlusion",
            Role::Emissive => "emissive",
            Role::Clearcoat => "clearcoat",
            Role::Transmission => "transmission",
        }
    }

    /// The role of a `[material]` key.
    #[must_use]
    pub fn from_key(key: &str) -> Option<Role> {
        Role::ALL.into_iter().find(|r| r.key() == key)
    }

    /// The kind of output the role needs.
    #[must_use]
    pub fn value_type(self) -> ValueType {
        match self {
            Role::BaseColor | Role::Emissive => ValueType::Color,
            _ => ValueType::Scalar,
        }
    }

    /// The output names that play the role when the `[material]` table does not bind it,
    /// in order of preference.
    #[must_use]
    pub fn conventional_names(self) -> &'static [&'static str] {
        match self {
            Role::BaseColor => &["color", "base_color"],
            Role::Height => &["height"],
            Role::Kd => &["kd"],
            Role::Ks => &["ks"],
            Role::H => &["h"],
            Role::Roughness => &["roughness"],
            Role::Metallic => &["metallic"],
            Role::Occlusion => &["occlusion"],
            Role::Emissive => &["emissive"],
            Role::Clearcoat => &["clearcoat"],
            Role::Transmission => &["transmission"],
        }
    }

    /// The valid keys, comma-separated, for error messages.
    #[must_use]
    pub fn valid_keys() -> String {
        Role::ALL.map(Role::key).join(", ")
    }
}

/// One `role = "output"` line of the `[material]` table.
#[derive(Clone, Debug, PartialEq)]
pub struct RoleBinding {
    /// The role.
    pub role: Role,
    /// The output that plays it.
    pub output: String,
    /// Where the output name stands.
    pub span: Span,
}
