//! Integer hashing of lattice coordinates and seeds.
//!
//! Lattice noises need a random value per integer lattice point that depends only on the
//! point and the seed. Instead of a full grid in memory, proctex hashes the coordinates:
//! each axis is multiplied by its own large odd constant, the products are summed (the x
//! product xor-ed with the seed first; the key function's documentation says why not a xor of all), and the result is finalised by `lowbias32` (Chris Wellons, "Prospecting
//! for hash functions", 2018: `x ^= x >> 16; x *= 0x7feb352d; x ^= x >> 15; x *= 0x846ca68b;
//! x ^= x >> 16`, a bijection of `u32` with low avalanche bias). The classic permutation-table
//! scheme of the seed is provided by the white-noise module; both are deterministic.

use crate::lane::Uint;

/// Odd per-axis multipliers (x, y, z, t): large primes with well-spread bits.
pub const AXIS_PRIMES: [u32; 4] = [0x8da6_b343, 0xd816_3841, 0xcb1a_b31f, 0x9e37_79b9];

/// `lowbias32` finaliser: a bijection of `u32` with good avalanche.
#[inline(always)]
#[must_use]
pub fn mix32<U: Uint>(mut x: U) -> U {
    x = x ^ (x >> 16);
    x = x.wmul(U::splat(0x7feb_352d));
    x = x ^ (x >> 15);
    x = x.wmul(U::splat(0x846c_a68b));
    x ^ (x >> 16)
}

/// Hash of the integer lattice point `coords` under `seed` (coordinates as two's-complement
/// bits, so negative points hash as well as positive ones).
#[inline(always)]
#[must_use]
pub fn lattice<U: Uint, const D: usize>(seed: u32, coords: [U; D]) -> U {
    mix32(key(seed, coords))
}

/// The unmixed key of [`lattice`] and [`multiplicative`]:
/// `k = (seed ⊕ c₀·p₀) + c₁·p₁ + c₂·p₂ + …` (mod 2³²).
///
/// The products are summed, not xor-ed: the xor of two's-complement products is symmetric
/// under negation, `(−a) ⊕ (−b) = a ⊕ b` whenever `a` and `b` have the same number of
/// trailing zeros (`−a = ¬(a − 1)`: the bits above the lowest set bit are inverted, the
/// rest kept), so with `k = seed ⊕ c₀p₀ ⊕ c₁p₁` the cells `c` and `−c` share their key for
/// a third of all cells (10 922 pairs among the 65 536 cells of `[−128, 128)²`; in 3D the
/// same holds for the sign flips of any two axes) — the noise then repeats, point-mirrored
/// through the origin, on those cells. A sum has no such symmetry (its collisions are those
/// of a random function; tested). The seed enters by xor on the x product, not as a
/// summand, so that seeds are not translates of each other (with `seed + Σ`, seed
/// `s + p₀` would be seed `s` moved by one cell).
#[inline(always)]
pub(crate) fn key<U: Uint, const D: usize>(seed: u32, coords: [U; D]) -> U {
    let mut h = coords[0].wmul(U::splat(AXIS_PRIMES[0])) ^ U::splat(seed);
    axes!(a < D, {
        if a > 0 {
            h = h.wadd(coords[a].wmul(U::splat(AXIS_PRIMES[a])));
        }
    });
    h
}

/// The key terms of [`lattice`] and [`multiplicative`] (their unmixed key
/// `k = (seed ⊕ c₀·p₀) + c₁·p₁ + …`) for `S` lattice coordinates per axis — the `S`
/// neighbours of a cell along each axis (an interpolation footprint) — so that each of the
/// `Sᴰ` corners costs `D − 1` additions and no multiply: `termsₐ[k] = cₐ[k]·pₐ` (x: `⊕ seed`)
/// and the corner `(k₀, …)` has the key `terms₀[k₀] + terms₁[k₁] + …`, summed in the key's
/// order, so the same bits as the key of its coordinates. A corner loop that LLVM keeps
/// rolled (the portable level's) would otherwise multiply `D` times per corner.
#[derive(Clone, Copy, Debug)]
pub struct AxisKeys<U, const D: usize, const S: usize> {
    terms: [[U; S]; D],
}

impl<U: Uint, const D: usize, const S: usize> AxisKeys<U, D, S> {
    /// The terms of the coordinates `coords[a][k]` (any integers: wrapped neighbours too).
    #[inline(always)]
    #[must_use]
    pub fn new(seed: u32, coords: &[[U; S]; D]) -> Self {
        let mut terms = [[U::splat(0); S]; D];
        axes!(a < D, {
            for k in 0..S {
                let t = coords[a][k].wmul(U::splat(AXIS_PRIMES[a]));
                terms[a][k] = if a == 0 { t ^ U::splat(seed) } else { t };
            }
        });
        AxisKeys { terms }
    }

    /// The terms of the consecutive coordinates `first[a] + k` (no period), one multiply
    /// per axis: `(c + k)·p = c·p + k·p` in wrapping arithmetic.
    #[inline(always)]
    #[must_use]
    pub fn consecutive(seed: u32, first: [U; D]) -> Self {
        let mut terms = [[U::splat(0); S]; D];
        axes!(a < D, {
            let base = first[a].wmul(U::splat(AXIS_PRIMES[a]));
            for k in 0..S {
                let t = base.wadd(U::splat((k as u32).wrapping_mul(AXIS_PRIMES[a])));
                terms[a][k] = if a == 0 { t ^ U::splat(seed) } else { t };
            }
        });
        AxisKeys { terms }
    }

    /// The key of the corner with index `k[a]` along each axis.
    #[inline(always)]
    #[must_use]
    pub fn key(&self, k: [usize; D]) -> U {
        let mut h = self.terms[0][k[0]];
        axes!(a < D, {
            if a > 0 {
                h = h.wadd(self.terms[a][k[a]]);
            }
        });
        h
    }
}

impl<U: Uint, const D: usize> AxisKeys<U, D, 2> {
    /// The key of a cell corner numbered by its bits, bit `a` set for the upper neighbour
    /// along axis `a`.
    #[inline(always)]
    #[must_use]
    pub fn corner(&self, corner: usize) -> U {
        let mut k = [0; D];
        axes!(a < D, k[a] = corner >> a & 1);
        self.key(k)
    }

    /// [`lattice`] of the corner, per lane, that is one step up along the axes where
    /// `step[a]` is set (simplex corners, whose steps differ between lanes): `D` selects.
    #[inline(always)]
    #[must_use]
    pub fn lattice_stepped(&self, step: [U::M; D]) -> U {
        let mut h = U::select(step[0], self.terms[0][1], self.terms[0][0]);
        axes!(a < D, {
            if a > 0 {
                h = h.wadd(U::select(step[a], self.terms[a][1], self.terms[a][0]));
            }
        });
        mix32(h)
    }
}

/// Multiplier of [`multiplicative`] (FastNoise Lite's hash constant, an odd number with
/// well-spread bits).
pub const MULT_HASH: u32 = 0x27d4_eb2d;

/// A cheap lattice hash whose **high bits** are well mixed: the key
/// `k = (seed ⊕ c₀·p₀) + c₁·p₁ + …` (the [`AXIS_PRIMES`] `pₐ`, as in [`lattice`]) is folded
/// once, `k ⊕ (k >> 16)`, and multiplied by `K =` [`MULT_HASH`] mod 2³² — multiplicative
/// hashing (Knuth, *The Art of Computer Programming* vol. 3, §6.4: the top bits of an odd
/// multiple depend on every bit of the key), close to the hash FastNoise Lite uses for its
/// gradient noises. One multiply per corner against the three of [`lattice`] once the
/// per-axis products are shared between corners. Without the fold the hash of `c + x` is
/// a fixed function of the hash of `c` plus a constant (the key is linear in the cell), and
/// the top 4 bits of neighbours are far from independent: over a 256² block of cells the
/// χ² of the pair (cell, +x neighbour) on 255 degrees of freedom is 58 084 for seed 12345
/// (516 541 for seed 0) without the fold and 281 (263) with it, against a mean of 255
/// (computed with a replica of this function; the unit test below checks the folded form).
/// The low bits are weak (bit 0 is a xor of key bits), so callers take the top bits
/// (`>> (32 − k)`).
#[inline(always)]
#[must_use]
pub fn multiplicative<U: Uint, const D: usize>(seed: u32, coords: [U; D]) -> U {
    multiplicative_key(key(seed, coords))
}

/// [`multiplicative`] from its key `k` (for callers that build the key from shared
/// per-axis products): `(k ⊕ (k >> 16))·K`.
#[inline(always)]
#[must_use]
pub fn multiplicative_key<U: Uint>(k: U) -> U {
    (k ^ (k >> 16)).wmul(U::splat(MULT_HASH))
}

/// 64-bit `splitmix64` step (Steele, Lea and Flood 2014), used to derive seeds.
#[must_use]
pub fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Per-node seed from a document seed and the node's name: FNV-1a (64-bit) of the name,
/// mixed with the document seed through `splitmix64`. Renaming or editing one node never
/// changes another node's seed.
#[must_use]
pub fn derive_seed(doc_seed: u64, name: &str) -> u32 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in name.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    let z = splitmix64(doc_seed ^ splitmix64(h));
    (z ^ (z >> 32)) as u32
}

/// A small deterministic generator (`splitmix64`) for building per-seed tables.
#[derive(Clone, Debug)]
pub struct SplitMix(u64);

impl SplitMix {
    /// A generator started from `seed`.
    #[must_use]
    pub fn new(seed: u64) -> Self {
        SplitMix(seed)
    }
    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        splitmix64(self.0.wrapping_sub(0x9e37_79b9_7f4a_7c15))
    }
    /// A float uniform in `[0, 1)` with 24 random bits.
    pub fn next_f32(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 * (1.0 / 16_777_216.0)
    }
    /// A float uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.next_f32()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::chi2_uniform as chi2;
    use crate::lane::{U32x8, WIDTH};

    #[test]
    fn lane_hash_equals_scalar_hash() {
        let xs = U32x8(core::array::from_fn(|i| (i as i32 - 4) as u32));
        let ys = U32x8::splat(17);
        let h = lattice::<U32x8, 2>(99, [xs, ys]);
        for i in 0..WIDTH {
            assert_eq!(h.0[i], lattice::<u32, 2>(99, [xs.0[i], 17]));
        }
    }

    #[test]
    fn axis_keys_equal_the_key_of_every_corner() {
        // Coordinates near the wrap of u32 and negative ones, arbitrary neighbours (as a
        // period's wrap gives) and consecutive ones.
        let c = |a: u32, k: u32| {
            U32x8(core::array::from_fn(|i| {
                (i as u32)
                    .wrapping_mul(0x9e37_79b9 ^ a)
                    .wrapping_add(k.wrapping_mul(0x7fff_fff1))
            }))
        };
        let coords: [[U32x8; 4]; 3] =
            core::array::from_fn(|a| core::array::from_fn(|k| c(a as u32, k as u32)));
        let any = AxisKeys::<U32x8, 3, 4>::new(0xdead_beef, &coords);
        let first = [coords[0][0], coords[1][0], coords[2][0]];
        let next = AxisKeys::<U32x8, 3, 4>::consecutive(0xdead_beef, first);
        for k0 in 0..4 {
            for k1 in 0..4 {
                for k2 in 0..4 {
                    let at = [coords[0][k0], coords[1][k1], coords[2][k2]];
                    assert_eq!(any.key([k0, k1, k2]), key(0xdead_beef, at));
                    let step = |a: usize, k: usize| first[a].wadd(U32x8::splat(k as u32));
                    let up = [step(0, k0), step(1, k1), step(2, k2)];
                    assert_eq!(next.key([k0, k1, k2]), key(0xdead_beef, up));
                }
            }
        }
        let pairs = [[coords[0][0], coords[0][3]], [coords[1][2], coords[1][1]]];
        let cell = AxisKeys::<U32x8, 2, 2>::new(5, &pairs);
        for corner in 0..4 {
            let at = [pairs[0][corner & 1], pairs[1][corner >> 1]];
            assert_eq!(cell.corner(corner), key(5, at));
        }
    }

    #[test]
    fn stepped_axis_keys_equal_lattice_at_every_corner() {
        use crate::lane::{M32x8, Uint};
        let cx = U32x8(core::array::from_fn(|i| (i as i32 * 977 - 3000) as u32));
        let cy = U32x8(core::array::from_fn(|i| {
            (i as u32).wrapping_mul(0x9e37_79b9)
        }));
        let keys = AxisKeys::<U32x8, 2, 2>::consecutive(7, [cx, cy]);
        for corner in 0..4u32 {
            // A different corner per lane too: lane i steps by the bits of corner ^ i.
            let m = |axis: u32| {
                M32x8(core::array::from_fn(|i| {
                    if ((corner ^ i as u32) >> axis) & 1 == 1 {
                        u32::MAX
                    } else {
                        0
                    }
                }))
            };
            let h = keys.lattice_stepped([m(0), m(1)]);
            for i in 0..WIDTH {
                let d = corner ^ i as u32;
                let c = [cx.0[i].wadd(d & 1), cy.0[i].wadd(d >> 1 & 1)];
                assert_eq!(h.0[i], lattice::<u32, 2>(7, c), "corner {corner}, lane {i}");
            }
        }
    }

    #[test]
    fn multiplicative_top_bits_are_uniform_and_independent_between_neighbours() {
        // The 4 top bits are the hashed Perlin gradient index. Over a 256² block of cells
        // they are uniform (χ² with 15 degrees of freedom: mean 15, sd √30 ≈ 5.5), and the
        // pair of indices of a cell and of its +x, +y or diagonal neighbour is uniform over
        // the 256 pairs (χ², 255 dof, sd ≈ 22.6): bounds at about 6 sd.
        for seed in [0, 1, 7, 99, 12345, 0x8000_0005] {
            let top = |x: i32, y: i32| multiplicative::<u32, 2>(seed, [x as u32, y as u32]) >> 28;
            let mut single = [0u32; 16];
            let mut pairs = [[0u32; 256]; 3];
            for y in -128..128 {
                for x in -128..128 {
                    let h = top(x, y);
                    single[h as usize] += 1;
                    for (k, (dx, dy)) in [(1, 0), (0, 1), (1, 1)].into_iter().enumerate() {
                        pairs[k][(h * 16 + top(x + dx, y + dy)) as usize] += 1;
                    }
                }
            }
            assert!(chi2(&single) < 50.0, "seed {seed}: {}", chi2(&single));
            for (k, p) in pairs.iter().enumerate() {
                assert!(chi2(p) < 390.0, "seed {seed}, pairs {k}: {}", chi2(p));
            }
        }
    }

    #[test]
    fn derived_seeds_differ_by_name_and_document_seed() {
        assert_ne!(derive_seed(7, "base"), derive_seed(7, "rough"));
        assert_ne!(derive_seed(7, "base"), derive_seed(8, "base"));
        assert_eq!(derive_seed(7, "base"), derive_seed(7, "base"));
    }

    #[test]
    fn hash_bits_are_balanced() {
        // Each output bit of a good hash over consecutive inputs is set about half the time:
        // for n = 65536 draws the count is Binomial(n, 1/2), sd = 128; allow 5 sd.
        let n = 65536u32;
        for bit in 0..32 {
            let ones = (0..n)
                .filter(|&i| lattice::<u32, 1>(1, [i]) >> bit & 1 == 1)
                .count();
            assert!((ones as i64 - 32768).abs() < 640, "bit {bit}: {ones}");
        }
    }

    #[test]
    fn lattice_keys_collide_only_as_often_as_random_ones() {
        // `lattice` and `multiplicative` are bijections of the key, so equal hashes are
        // equal keys. A random 32-bit function over n = 65 536 cells has about
        // n²/2³³ = 0.5 colliding pairs (Poisson: more than 5 has probability 1.4e-5).
        // The former xor key `seed ⊕ c₀p₀ ⊕ c₁p₁` gave 10 922 pairs on [−128, 128)²,
        // every one a point pair c, −c.
        let dupes = |v: &mut Vec<u32>| {
            v.sort_unstable();
            v.windows(2).filter(|w| w[0] == w[1]).count()
        };
        for seed in [0, 1, 7, 0x8000_0005] {
            let mut v2: Vec<u32> = (-128..128)
                .flat_map(|y| {
                    (-128..128).map(move |x| lattice::<u32, 2>(seed, [x as u32, y as u32]))
                })
                .collect();
            let mut v3: Vec<u32> = (-20..20)
                .flat_map(|z| {
                    (-20..20).flat_map(move |y| {
                        (-20..20).map(move |x| {
                            multiplicative::<u32, 3>(seed, [x as u32, y as u32, z as u32])
                        })
                    })
                })
                .collect();
            assert!(dupes(&mut v2) <= 5, "seed {seed}: 2D {}", dupes(&mut v2));
            assert!(dupes(&mut v3) <= 5, "seed {seed}: 3D {}", dupes(&mut v3));
            // The mirrored pairs of the xor key: c and −c with odd coordinates.
            for c in [[1i32, 1], [3, -5], [-7, 9], [127, 33]] {
                let h = |c: [i32; 2]| lattice::<u32, 2>(seed, [c[0] as u32, c[1] as u32]);
                assert_ne!(h(c), h([-c[0], -c[1]]), "seed {seed}, cell {c:?}");
            }
        }
    }
}
