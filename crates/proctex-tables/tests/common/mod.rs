//! Helpers shared by the tables' test files.

use proctex_tables::Table;

/// A deterministic pseudo-random table (values in [0, 1)) from the 64-bit LCG of Knuth's
/// MMIX constants, started at `state`: each value is the top 24 bits of the next state.
#[allow(dead_code)] // not every test file uses both forms
pub(crate) fn lcg_table(w: usize, h: usize, ch: usize, state: u64) -> Table {
    let mut s = state;
    let data = (0..w * h * ch)
        .map(|_| {
            s = s
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            ((s >> 40) as f32) / (1u64 << 24) as f32
        })
        .collect();
    Table::new(w, h, ch, data).unwrap()
}

/// [`lcg_table`] started from a scramble of `seed` (`seed·a + 1`), so small seeds give
/// unrelated tables.
#[allow(dead_code)]
pub(crate) fn random_table(w: usize, h: usize, ch: usize, seed: u64) -> Table {
    lcg_table(
        w,
        h,
        ch,
        seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1),
    )
}
