//! The per-cell updates of both reactions and the band loop that streams rows through
//! several time levels, compiled once per instruction-set level
//! ([`proctex_fields::dispatch::Level`]) and chosen at run time, so `PROCTEX_LEVEL` lowers it
//! like every kernel.

use proctex_fields::dispatch::{self, Level};

use super::{GrayScott, Turing};

/// Read-only view of the current time level.
pub(super) struct Planes<'a> {
    pub(super) u: &'a [f32],
    pub(super) v: &'a [f32],
    pub(super) aux: &'a [f32],
    pub(super) w: usize,
    pub(super) h: usize,
}

/// The neighbourhood of one cell for both species.
#[derive(Clone, Copy)]
pub(super) struct Hood {
    l: f32,
    r: f32,
    t: f32,
    b: f32,
    c: f32,
}

/// One cell's update, shared by the vectorised interior and the wrap columns so that every
/// cell is computed by the same expression.
pub(super) trait CellKernel: Sync {
    const USES_AUX: bool;
    fn cell(&self, u: Hood, v: Hood, aux: f32) -> (f32, f32);
}

/// The Gray-Scott step in weight form: with `ux = dt·Du·αx` (and so on),
/// `u' = wu·u + ux (u[x−1] + u[x+1]) + uy (u[y−1] + u[y+1]) + dt F − dt u v²` and
/// `v' = wv·v + vx (…) + vy (…) + dt u v²`, where `wu = 1 − 2ux − 2uy − dt F` and
/// `wv = 1 − 2vx − 2vy − dt (F + k)` are the centre weights whose non-negativity is the
/// enforced stability bound.
#[derive(Clone, Copy)]
pub(super) struct GsKernel {
    ux: f32,
    uy: f32,
    vx: f32,
    vy: f32,
    wu: f32,
    wv: f32,
    dt: f32,
    dt_f: f32,
}

impl GsKernel {
    pub(super) fn new(g: &GrayScott) -> Self {
        let (ux, uy) = (g.dt * g.du * g.anisotropy.x, g.dt * g.du * g.anisotropy.y);
        let (vx, vy) = (g.dt * g.dv * g.anisotropy.x, g.dt * g.dv * g.anisotropy.y);
        GsKernel {
            ux,
            uy,
            vx,
            vy,
            wu: 1.0 - 2.0 * (ux + uy) - g.dt * g.feed,
            wv: 1.0 - 2.0 * (vx + vy) - g.dt * (g.feed + g.kill),
            dt: g.dt,
            dt_f: g.dt * g.feed,
        }
    }
}

impl CellKernel for GsKernel {
    const USES_AUX: bool = false;
    #[inline(always)]
    fn cell(&self, u: Hood, v: Hood, _aux: f32) -> (f32, f32) {
        let r = self.dt * (u.c * v.c * v.c);
        let nu = self.wu * u.c + self.ux * (u.l + u.r) + self.uy * (u.t + u.b) + (self.dt_f - r);
        let nv = self.wv * v.c + self.vx * (v.l + v.r) + self.vy * (v.t + v.b) + r;
        (nu, nv)
    }
}

#[derive(Clone, Copy)]
pub(super) struct TuringKernel {
    ax: f32,
    ay: f32,
    bx: f32,
    by: f32,
    dts: f32,
}

impl TuringKernel {
    pub(super) fn new(t: &Turing) -> Self {
        TuringKernel {
            ax: t.dt * t.da * t.anisotropy.x,
            ay: t.dt * t.da * t.anisotropy.y,
            bx: t.dt * t.db * t.anisotropy.x,
            by: t.dt * t.db * t.anisotropy.y,
            dts: t.dt * t.s,
        }
    }
}

impl CellKernel for TuringKernel {
    const USES_AUX: bool = true;
    #[inline(always)]
    fn cell(&self, a: Hood, b: Hood, beta: f32) -> (f32, f32) {
        let lap_a = self.ax * ((a.l + a.r) - (a.c + a.c)) + self.ay * ((a.t + a.b) - (a.c + a.c));
        let lap_b = self.bx * ((b.l + b.r) - (b.c + b.c)) + self.by * ((b.t + b.b) - (b.c + b.c));
        let ab = a.c * b.c;
        let na = a.c + self.dts * (16.0 - ab) + lap_a;
        let nb = b.c + self.dts * (ab - b.c - beta) + lap_b;
        (na.max(0.0), nb.max(0.0))
    }
}

/// One band's share of a pass: rows `y0 .. y0 + rows` of the output after `levels` steps.
pub(super) struct BandJob<'a, 'b> {
    pub(super) src: &'a Planes<'b>,
    pub(super) y0: usize,
    pub(super) levels: usize,
}

impl BandJob<'_, '_> {
    /// Runs the band at the preferred level ([`dispatch::preferred`]).
    pub(super) fn dispatch<K: CellKernel>(
        &self,
        k: &K,
        ring: &mut [f32],
        ou: &mut [f32],
        ov: &mut [f32],
    ) {
        self.run_at(dispatch::preferred(), k, ring, ou, ov);
    }

    /// Runs the band with the loop compiled for `level` (the portable loop when this CPU or
    /// build lacks it). Every level performs the same IEEE-754 operations in the same order
    /// (Rust never contracts `a * b + c`), so the bits do not depend on it (tested).
    pub(super) fn run_at<K: CellKernel>(
        &self,
        level: Level,
        k: &K,
        ring: &mut [f32],
        ou: &mut [f32],
        ov: &mut [f32],
    ) {
        #[cfg(target_arch = "x86_64")]
        {
            let level = level.min(dispatch::detected());
            if level == Level::Avx512 {
                // SAFETY: the CPU has AVX-512 F/VL/BW/DQ, AVX2 and FMA (`detected` checked
                // them); the function has no other requirement.
                unsafe { self.run_avx512(k, ring, ou, ov) };
                return;
            }
            if level == Level::Avx2 {
                // SAFETY: the CPU has AVX2 and FMA (`detected` checked them).
                unsafe { self.run_avx2(k, ring, ou, ov) };
                return;
            }
        }
        let _ = level;
        self.run(k, ring, ou, ov);
    }

    /// The loop compiled with the AVX2 level's features.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn run_avx2<K: CellKernel>(
        &self,
        k: &K,
        ring: &mut [f32],
        ou: &mut [f32],
        ov: &mut [f32],
    ) {
        self.run(k, ring, ou, ov);
    }

    /// The loop compiled with the AVX-512 level's features.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma,avx512f,avx512vl,avx512bw,avx512dq")]
    unsafe fn run_avx512<K: CellKernel>(
        &self,
        k: &K,
        ring: &mut [f32],
        ou: &mut [f32],
        ov: &mut [f32],
    ) {
        self.run(k, ring, ou, ov);
    }

    /// The pipeline: at iteration `t`, level `j` (1-based) computes its row `t − (j − 1)`,
    /// which needs level `j − 1`'s rows `t − j ..= t − j + 2` — the three its ring holds after
    /// level `j − 1` computed row `t − j + 2` earlier in the same iteration. Level `j` covers
    /// the rows `y0 − (L − j) .. y0 + rows + (L − j)`, the halo that level `L` needs.
    #[inline(always)]
    fn run<K: CellKernel>(&self, k: &K, ring: &mut [f32], ou: &mut [f32], ov: &mut [f32]) {
        let src = self.src;
        let (w, h) = (src.w, src.h);
        let levels = self.levels;
        let rows = ou.len() / w;
        let y0 = self.y0 as isize;
        let last = levels as isize - 1;
        fn src_row(p: &[f32], r: isize, w: usize, h: usize) -> &[f32] {
            let y = r.rem_euclid(h as isize) as usize;
            &p[y * w..y * w + w]
        }
        let src_row = |p, r| src_row(p, r, w, h);
        let level_len = 2 * 3 * w;
        for t in (y0 - last)..(y0 + rows as isize + last) {
            for j in 1..=levels {
                let r = t - (j as isize - 1);
                let halo = (levels - j) as isize;
                if r < y0 - halo || r >= y0 + rows as isize + halo {
                    continue;
                }
                // Level j − 1 is read-only here, level j (a ring or the output) is written.
                let (below, above) = ring.split_at_mut((j - 1).min(levels - 1) * level_len);
                let aux = if K::USES_AUX {
                    src_row(src.aux, r)
                } else {
                    src_row(src.u, r)
                };
                let (ins_u, ins_v): ([&[f32]; 3], [&[f32]; 3]) = if j == 1 {
                    (
                        [
                            src_row(src.u, r - 1),
                            src_row(src.u, r),
                            src_row(src.u, r + 1),
                        ],
                        [
                            src_row(src.v, r - 1),
                            src_row(src.v, r),
                            src_row(src.v, r + 1),
                        ],
                    )
                } else {
                    let lv = &below[(j - 2) * level_len..(j - 1) * level_len];
                    let slot = |sp: usize, rr: isize| {
                        let s = rr.rem_euclid(3) as usize;
                        &lv[(sp * 3 + s) * w..(sp * 3 + s) * w + w]
                    };
                    (
                        [slot(0, r - 1), slot(0, r), slot(0, r + 1)],
                        [slot(1, r - 1), slot(1, r), slot(1, r + 1)],
                    )
                };
                if j == levels {
                    let i = (r - y0) as usize * w;
                    update_row(k, ins_u, ins_v, aux, &mut ou[i..i + w], &mut ov[i..i + w]);
                } else {
                    let s = r.rem_euclid(3) as usize;
                    let lv = &mut above[..level_len];
                    let (su, sv) = lv.split_at_mut(3 * w);
                    update_row(
                        k,
                        ins_u,
                        ins_v,
                        aux,
                        &mut su[s * w..s * w + w],
                        &mut sv[s * w..s * w + w],
                    );
                }
            }
        }
    }
}

#[inline(always)]
fn update_row<K: CellKernel>(
    k: &K,
    u: [&[f32]; 3],
    v: [&[f32]; 3],
    aux: &[f32],
    ou: &mut [f32],
    ov: &mut [f32],
) {
    let w = ou.len();
    let [ut, uc, ub] = u;
    let [vt, vc, vb] = v;
    let edge = |x: usize, xl: usize, xr: usize| {
        let hu = Hood {
            l: uc[xl],
            r: uc[xr],
            t: ut[x],
            b: ub[x],
            c: uc[x],
        };
        let hv = Hood {
            l: vc[xl],
            r: vc[xr],
            t: vt[x],
            b: vb[x],
            c: vc[x],
        };
        k.cell(hu, hv, aux[x])
    };
    let (a, b) = edge(0, w - 1, 1);
    ou[0] = a;
    ov[0] = b;
    let (a, b) = edge(w - 1, w - 2, 0);
    ou[w - 1] = a;
    ov[w - 1] = b;
    // Interior: every slice re-cut to the same length n so the loop has no bounds checks.
    let n = w - 2;
    let (ul, ucc, ur, utt, ubb) = (&uc[..n], &uc[1..=n], &uc[2..], &ut[1..=n], &ub[1..=n]);
    let (vl, vcc, vr, vtt, vbb) = (&vc[..n], &vc[1..=n], &vc[2..], &vt[1..=n], &vb[1..=n]);
    let aux = &aux[1..=n];
    let ou = &mut ou[1..=n];
    let ov = &mut ov[1..=n];
    for i in 0..n {
        let hu = Hood {
            l: ul[i],
            r: ur[i],
            t: utt[i],
            b: ubb[i],
            c: ucc[i],
        };
        let hv = Hood {
            l: vl[i],
            r: vr[i],
            t: vtt[i],
            b: vbb[i],
            c: vcc[i],
        };
        let (a, b) = k.cell(hu, hv, aux[i]);
        ou[i] = a;
        ov[i] = b;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reaction_diffusion::{GrayScottPreset, Seeding, Simulation};

    fn bits(p: &[f32]) -> Vec<u32> {
        p.iter().map(|x| x.to_bits()).collect()
    }

    #[test]
    fn every_instruction_set_level_gives_the_same_bits() {
        let g = GrayScott::preset(GrayScottPreset::Spots);
        let sim = Simulation::gray_scott(64, 48, g, &Seeding::default(), 1).unwrap();
        let k = GsKernel::new(&g);
        let src = Planes {
            u: sim.u(),
            v: sim.v(),
            aux: &[],
            w: 64,
            h: 48,
        };
        let job = BandJob {
            src: &src,
            y0: 0,
            levels: 3,
        };
        let mut ring = vec![0.0; 2 * 2 * 3 * 64];
        let (mut u0, mut v0) = (vec![0.0; 64 * 48], vec![0.0; 64 * 48]);
        job.run(&k, &mut ring, &mut u0, &mut v0);
        assert_ne!(bits(&u0), bits(sim.u()), "the steps changed nothing");
        for level in Level::available() {
            let (mut u1, mut v1) = (vec![0.0; 64 * 48], vec![0.0; 64 * 48]);
            job.run_at(level, &k, &mut ring, &mut u1, &mut v1);
            assert_eq!(bits(&u0), bits(&u1), "{level:?}");
            assert_eq!(bits(&v0), bits(&v1), "{level:?}");
        }
    }
}
