//! Named Gray-Scott parameter sets from Pearson's (1993) parameter map.

/// Named Gray-Scott parameter sets, with `(F, k)` taken from the regions of Pearson's (1993)
/// parameter map (his Fig. 3) where each kind of pattern forms. All use Pearson's diffusion
/// rates in grid units (`Du = 0.2097152`, `Dv = 0.1048576`, `dt = 1`; see the module
/// documentation). Where a class letter is given it is the one R. Munafo's *xmorphia*
/// atlas assigns to exactly these `(F, k)` in its replot of Pearson's classes; the other
/// values lie in the regions Pearson describes (stationary spots, "negative" spots,
/// self-replicating spots) without a letter claimed here. Each preset's class is checked
/// statistically by the tests (spot counts by flood fill, elongation, coverage).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GrayScottPreset {
    /// Separate round spots of `v` on a `u`-rich background (stationary solitons):
    /// `F = 0.030`, `k = 0.062`.
    Spots,
    /// Long worm-like stripes that grow from every seed and align into parallel rows
    /// (Pearson's class μ): `F = 0.050`, `k = 0.065`.
    Stripes,
    /// A connected maze of `v` filling the plane (Pearson's class κ: loops that grow and fold
    /// into a labyrinth): `F = 0.062`, `k = 0.063`.
    Labyrinth,
    /// The negative of spots: a connected `v`-rich plane pierced by round holes:
    /// `F = 0.039`, `k = 0.058`.
    Holes,
    /// Spots that grow and split in two, repeatedly, until they fill the plane
    /// (self-replicating spots): `F = 0.0367`, `k = 0.0649`.
    Mitosis,
}

impl GrayScottPreset {
    /// Every preset, in declaration order.
    pub const ALL: [GrayScottPreset; 5] = [
        GrayScottPreset::Spots,
        GrayScottPreset::Stripes,
        GrayScottPreset::Labyrinth,
        GrayScottPreset::Holes,
        GrayScottPreset::Mitosis,
    ];

    /// `(F, k)` of the preset.
    #[must_use]
    pub fn feed_kill(self) -> (f32, f32) {
        match self {
            GrayScottPreset::Spots => (0.030, 0.062),
            GrayScottPreset::Stripes => (0.050, 0.065),
            GrayScottPreset::Labyrinth => (0.062, 0.063),
            GrayScottPreset::Holes => (0.039, 0.058),
            GrayScottPreset::Mitosis => (0.0367, 0.0649),
        }
    }

    /// Lower-case name (`"spots"`, `"stripes"`, `"labyrinth"`, `"holes"`, `"mitosis"`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            GrayScottPreset::Spots => "spots",
            GrayScottPreset::Stripes => "stripes",
            GrayScottPreset::Labyrinth => "labyrinth",
            GrayScottPreset::Holes => "holes",
            GrayScottPreset::Mitosis => "mitosis",
        }
    }

    /// The preset with the given [`name`](Self::name).
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.name() == name)
    }
}
