//! Cellular, sparse-convolution, Gabor and Fourier noise sources, and the domain warp.

use proctex_fields::fourier::{Amplitudes, FourierSynth, PeriodicGrid, Spectrum};
use proctex_fields::gabor::{Gabor, GaborOrientation};
use proctex_fields::sparse_convolution::{SparseConvolution, SparseKernel};
use proctex_fields::worley::{FeaturePoints, Metric, Worley, WorleyOutput};

use crate::compile::NodeCtx;
use crate::error::{ErrorKind, GraphError};
use crate::program::{Op, ValReg};
use crate::registry::{
    DefaultValue as D, InputType, NodeSpec, OutputRule, ParamKind as K, ParamSpec, RangeRule,
};

use super::lattice::{period_of, FREQUENCY, PERIOD};

/// `dimensions` for the 2D/3D noises of this file.
const DIMENSIONS_23: ParamSpec = ParamSpec {
    name: "dimensions",
    kind: K::Integer { min: 2, max: 3 },
    default: D::Integer(3),
    doc: "coordinates used: 2 = (x, y), 3 = (x, y, z)",
};

fn invalid(ctx: &NodeCtx<'_, '_>, key: &str, msg: impl core::fmt::Display) -> GraphError {
    GraphError::new(ErrorKind::InvalidValue, msg.to_string())
        .node(ctx.name())
        .key(key)
}

choices! {
    /// Worley's outputs.
    WORLEY_OUTPUTS, fn worley_output(ctx) -> WorleyOutput {
        "f1" => WorleyOutput::F1,
        "f2" => WorleyOutput::F2,
        "f2_minus_f1" => WorleyOutput::F2MinusF1,
        "cell" => WorleyOutput::CellValue,
    }
}

choices! {
    /// Worley's distance metrics (Minkowski's exponent from `exponent`).
    METRICS, fn metric(ctx) -> Metric {
        "euclidean" => Metric::Euclidean,
        "squared" => Metric::SquaredEuclidean,
        "manhattan" => Metric::Manhattan,
        "chebyshev" => Metric::Chebyshev,
        "minkowski" => Metric::Minkowski(ctx.number("exponent")?),
    }
}

choices! {
    /// Worley's feature-point processes (Poisson's mean from `density`).
    FEATURE_POINTS, fn feature_points(ctx) -> FeaturePoints {
        "cubic" => FeaturePoints::Cubic,
        "tetrahedral" => FeaturePoints::Tetrahedral,
        "poisson" => FeaturePoints::Poisson {
            mean: ctx.number("density")?,
        },
    }
}

choices! {
    /// Sparse convolution's radial kernels (the Gaussian's width from `sigma`).
    SPARSE_KERNELS, fn sparse_kernel(ctx) -> SparseKernel {
        "quartic" => SparseKernel::Quartic,
        "cosine" => SparseKernel::Cosine,
        "gaussian" => SparseKernel::GaussianWindowed {
            sigma: ctx.number("sigma")?,
        },
    }
}

choices! {
    /// Fourier synthesis's spectra (`beta`, or the band `f0`..`f1`).
    SPECTRA, fn spectrum(ctx) -> Spectrum {
        "power_law" => Spectrum::PowerLaw {
            beta: ctx.number("beta")?,
        },
        "band_pass" => Spectrum::BandPass {
            f0: ctx.number("f0")?,
            f1: ctx.number("f1")?,
        },
    }
}

choices! {
    /// Fourier synthesis's coefficient moduli.
    AMPLITUDES, fn amplitudes(ctx) -> Amplitudes {
        "fixed" => Amplitudes::Fixed,
        "rayleigh" => Amplitudes::Rayleigh,
    }
}

pub(crate) static WORLEY: NodeSpec = NodeSpec {
    name: "worley",
    family: "sources",
    summary: "Worley cellular noise: distances to the nearest feature points",
    doc: "F1 = min_k d(p, x_k), F2 = second smallest, F2 − F1, or a random value in [0, 1) \
          per cell; feature points one per cubic cell (jittered), one per simplex of the \
          skewed lattice (tetrahedral), or a Poisson number per cell; metrics euclidean, \
          squared, manhattan, chebyshev, minkowski. Distances in cell units, clamped to \
          r + 1/2 − jitter/2 (exact below it). Worley 1996.",
    params: &[
        FREQUENCY,
        DIMENSIONS_23,
        ParamSpec {
            name: "output",
            kind: K::Choice(WORLEY_OUTPUTS),
            default: D::Choice("f1"),
            doc: "which feature distance (or the cell value)",
        },
        ParamSpec {
            name: "metric",
            kind: K::Choice(METRICS),
            default: D::Choice("euclidean"),
            doc: "distance metric",
        },
        ParamSpec {
            name: "exponent",
            kind: K::Number {
                min: 0.25,
                max: 32.0,
            },
            default: D::Number(3.0),
            doc: "Minkowski exponent p (metric = minkowski only)",
        },
        ParamSpec {
            name: "points",
            kind: K::Choice(FEATURE_POINTS),
            default: D::Choice("cubic"),
            doc: "feature-point process",
        },
        ParamSpec {
            name: "density",
            kind: K::Number {
                min: 0.01,
                max: 16.0,
            },
            default: D::Number(1.0),
            doc: "mean points per cell (points = poisson only)",
        },
        ParamSpec {
            name: "jitter",
            kind: K::Number { min: 0.0, max: 1.0 },
            default: D::Number(1.0),
            doc: "displacement of the points from the cell centres",
        },
        ParamSpec {
            name: "search_radius",
            kind: K::Integer { min: 1, max: 2 },
            default: D::Absent,
            doc: "neighbourhood half-width: 1 = 3×3(×3) cells, 2 = 5×5(×5); none: the 3×3(×3) \
                  core plus the outer 5×5(×5) ring where it can hold a nearer point (cubic, \
                  exact), 2 for poisson, 1 for minkowski f1 and cell",
        },
        PERIOD,
    ],
    output: OutputRule::Scalar,
    range: RangeRule::Unit,
    compile: compile_worley,
};

fn compile_worley(ctx: &mut NodeCtx<'_, '_>) -> Result<ValReg, GraphError> {
    let metric = metric(ctx, "metric")?;
    let output = worley_output(ctx, "output")?;
    let points = feature_points(ctx, "points")?;
    if points == FeaturePoints::Tetrahedral {
        ctx.check_tileable(
            "tetrahedral worley cells (a skewed lattice scaled by an irrational factor) have no \
             axis-aligned integer periods; use points = \"cubic\" or \"poisson\"",
        )?;
    }
    let period = if points == FeaturePoints::Tetrahedral {
        [0; 4]
    } else {
        period_of(ctx, ctx.number("frequency")?, 1)?
    };
    if points == FeaturePoints::Tetrahedral && ctx.vector("period")?.iter().any(|&p| p != 0.0) {
        return Err(invalid(
            ctx,
            "period",
            "tetrahedral worley cells cannot be periodic (their lattice has no axis-aligned \
             integer periods)",
        ));
    }
    let mut w = Worley::new(ctx.seed(), ctx.integer("dimensions")? as usize)
        .with_metric(metric)
        .with_output(output)
        .with_jitter(ctx.number("jitter")?)
        .with_frequency(ctx.number("frequency")?)
        .with_points(points)
        .map_err(|e| invalid(ctx, "density", e))?
        .with_period(period)
        .map_err(|e| invalid(ctx, "period", e))?;
    if ctx.has("search_radius") {
        w = w.with_search_radius(ctx.integer("search_radius")? as u32);
    }
    Ok(ctx.field(w))
}

pub(crate) static SPARSE_CONVOLUTION: NodeSpec = NodeSpec {
    name: "sparse_convolution",
    family: "sources",
    summary: "Lewis's sparse convolution noise: Poisson impulses convolved with a radial kernel",
    doc: "n(x) = Σ_k a_k·h(|x − x_k|), a Poisson number of impulses per cell (cell = kernel \
          radius), amplitudes uniform in [−1, 1]; h tabulated against r². Variance \
          λ·(1/3)·∫h² (normalize divides by its square root: about [−3, 3]). Lewis 1989.",
    params: &[
        FREQUENCY,
        DIMENSIONS_23,
        ParamSpec {
            name: "density",
            kind: K::Number {
                min: 0.01,
                max: 32.0,
            },
            default: D::Number(10.0),
            doc: "mean impulses per cell (2, 3, 6, 10: from 10 it looks like lattice noise)",
        },
        ParamSpec {
            name: "kernel",
            kind: K::Choice(SPARSE_KERNELS),
            default: D::Choice("quartic"),
            doc: "(1 − r²)², (1 + cos πr)/2, or a Gaussian windowed by the raised cosine",
        },
        ParamSpec {
            name: "sigma",
            kind: K::Number {
                min: 0.01,
                max: 10.0,
            },
            default: D::Number(0.35),
            doc: "Gaussian width in kernel radii (kernel = gaussian only)",
        },
        ParamSpec {
            name: "normalize",
            kind: K::Bool,
            default: D::Bool(true),
            doc: "divide by the theoretical standard deviation",
        },
        PERIOD,
    ],
    output: OutputRule::Scalar,
    range: RangeRule::Signed,
    compile: compile_sparse,
};

fn compile_sparse(ctx: &mut NodeCtx<'_, '_>) -> Result<ValReg, GraphError> {
    let period = period_of(ctx, ctx.number("frequency")?, 1)?;
    let kernel = sparse_kernel(ctx, "kernel")?;
    let mut n = SparseConvolution::new(
        ctx.seed(),
        ctx.integer("dimensions")? as usize,
        ctx.number("density")?,
    )
    .map_err(|e| invalid(ctx, "density", e))?
    .with_kernel(kernel)
    .with_frequency(ctx.number("frequency")?)
    .with_period(period);
    if ctx.flag("normalize")? {
        n = n.normalized();
    }
    Ok(ctx.field(n))
}

pub(crate) static GABOR: NodeSpec = NodeSpec {
    name: "gabor",
    family: "sources",
    summary: "Gabor noise: band-pass sparse convolution with Gabor kernels (2D or 3D)",
    doc: "n(x) = Σ_k w_k·K·e^{−πa²|x − x_k|²}·cos(2πF₀(x − x_k)·ω + φ), Poisson impulses, \
          kernels truncated at 5 % of their peak; zero mean, unit variance (about [−3, 3]); \
          the spectrum peaks at F₀ along ω (or on the ring/sphere |f| = F₀ when isotropic: \
          ω uniform on the circle or the sphere per impulse). 3D: ω from orientation \
          (azimuth) and elevation. Lagae, Lefebvre, Drettakis, Dutré 2009.",
    params: &[
        ParamSpec {
            name: "dimensions",
            kind: K::Integer { min: 2, max: 3 },
            default: D::Integer(2),
            doc: "coordinates used: 2 = (x, y), 3 = (x, y, z)",
        },
        ParamSpec {
            name: "frequency",
            kind: K::Number {
                min: 0.0,
                max: 1.0e4,
            },
            default: D::Number(8.0),
            doc: "F₀, cycles per unit length",
        },
        ParamSpec {
            name: "bandwidth",
            kind: K::Number {
                min: 0.001,
                max: 1.0e4,
            },
            default: D::Number(2.0),
            doc: "a, the Gaussian's width in frequency (the kernel radius is 0.98/a)",
        },
        ParamSpec {
            name: "orientation",
            kind: K::Number {
                min: -1.0e6,
                max: 1.0e6,
            },
            default: D::Number(0.0),
            doc: "direction ω in degrees from +x (the azimuth, in the xy plane)",
        },
        ParamSpec {
            name: "elevation",
            kind: K::Number {
                min: -90.0,
                max: 90.0,
            },
            default: D::Number(0.0),
            doc: "3D: angle of ω above the xy plane in degrees (2D: the z = 0 slice, \
                  frequency F₀·cos(elevation))",
        },
        ParamSpec {
            name: "isotropic",
            kind: K::Bool,
            default: D::Bool(false),
            doc: "a random direction per impulse instead of the fixed orientation",
        },
        ParamSpec {
            name: "phase",
            kind: K::Number {
                min: -1.0e6,
                max: 1.0e6,
            },
            default: D::Number(0.0),
            doc: "φ in degrees",
        },
        ParamSpec {
            name: "density",
            kind: K::Number {
                min: 0.1,
                max: 64.0,
            },
            default: D::Number(20.0),
            doc: "mean impulses per cell of the kernel radius",
        },
        ParamSpec {
            name: "period",
            kind: K::Vector {
                len: 4,
                min: 0.0,
                max: 16_777_216.0,
                broadcast: true,
            },
            default: D::Vector(&[0.0, 0.0, 0.0, 0.0]),
            doc: "period per axis [x, y, z, t] in whole units (0 = not periodic; at least the \
                  kernel radius 0.98/bandwidth); the noise repeats exactly",
        },
    ],
    output: OutputRule::Scalar,
    range: RangeRule::Signed,
    compile: compile_gabor,
};

fn compile_gabor(ctx: &mut NodeCtx<'_, '_>) -> Result<ValReg, GraphError> {
    // Periods are whole units: a lattice of one "cell" per unit.
    let period = period_of(ctx, 1.0, 1)?;
    let orientation = if ctx.flag("isotropic")? {
        GaborOrientation::Isotropic
    } else if ctx.has("elevation") {
        GaborOrientation::Spherical {
            azimuth: ctx.number("orientation")?.to_radians(),
            elevation: ctx.number("elevation")?.to_radians(),
        }
    } else {
        GaborOrientation::Fixed(ctx.number("orientation")?.to_radians())
    };
    let g = Gabor::new(
        ctx.seed(),
        ctx.number("frequency")?,
        ctx.number("bandwidth")?,
    )
    .map_err(|e| invalid(ctx, e.name, e.clone()))?
    .with_orientation(orientation)
    .with_phase(ctx.number("phase")?.to_radians())
    .with_density(ctx.number("density")?)
    .map_err(|e| invalid(ctx, "density", e))?
    .with_dims(ctx.integer("dimensions")? as usize)
    .with_period(period)
    .map_err(|e| invalid(ctx, "period", e))?;
    Ok(ctx.field(g))
}

pub(crate) static FOURIER: NodeSpec = NodeSpec {
    name: "fourier",
    family: "sources",
    summary: "Fourier synthesis: a periodic grid with a prescribed power spectrum, sampled",
    doc: "X(k) = √P(|k|)·e^{iφ(k)} with X(−k) = conj X(k), inverse DFT, normalised to zero \
          mean and unit variance (about [−3, 3]); P(f) = f^−β or a band [f0, f1] (cycles per \
          period); sampled with bilinear (2D) or trilinear (3D) interpolation, repeating every \
          `period` units. The grid is built once when the graph compiles. Saupe 1988.",
    params: &[
        ParamSpec {
            name: "dimensions",
            kind: K::Integer { min: 2, max: 3 },
            default: D::Integer(2),
            doc: "2 = image over (x, y), 3 = volume over (x, y, z)",
        },
        ParamSpec {
            name: "size",
            kind: K::Integer { min: 2, max: 4096 },
            default: D::Integer(256),
            doc: "samples per axis, a power of two (3D: at most 256)",
        },
        ParamSpec {
            name: "spectrum",
            kind: K::Choice(SPECTRA),
            default: D::Choice("power_law"),
            doc: "P(f) = f^−β, or 1 on [f0, f1]",
        },
        ParamSpec {
            name: "beta",
            kind: K::Number {
                min: -4.0,
                max: 8.0,
            },
            default: D::Number(2.0),
            doc: "power-law exponent β (0 white, 1 pink, 2 brown)",
        },
        ParamSpec {
            name: "f0",
            kind: K::Number {
                min: 0.0,
                max: 1.0e4,
            },
            default: D::Number(4.0),
            doc: "lowest frequency of the band, cycles per period",
        },
        ParamSpec {
            name: "f1",
            kind: K::Number {
                min: 0.0,
                max: 1.0e4,
            },
            default: D::Number(16.0),
            doc: "highest frequency of the band, cycles per period",
        },
        ParamSpec {
            name: "amplitudes",
            kind: K::Choice(AMPLITUDES),
            default: D::Choice("fixed"),
            doc: "fixed moduli (random phases only) or complex Gaussian coefficients",
        },
        ParamSpec {
            name: "period",
            kind: K::Number {
                min: 1.0e-6,
                max: 1.0e6,
            },
            default: D::Number(1.0),
            doc: "field units per repetition",
        },
    ],
    output: OutputRule::Scalar,
    range: RangeRule::Signed,
    compile: compile_fourier,
};

fn compile_fourier(ctx: &mut NodeCtx<'_, '_>) -> Result<ValReg, GraphError> {
    let spectrum = spectrum(ctx, "spectrum")?;
    let amplitudes = amplitudes(ctx, "amplitudes")?;
    let synth = FourierSynth::new(ctx.seed(), spectrum).with_amplitudes(amplitudes);
    let n = ctx.integer("size")? as usize;
    let period = ctx.number("period")?;
    // The grid repeats every `period` units: it tiles the unit square when 1/period is a
    // whole number of repetitions across it (and the domain is axis-aligned).
    ctx.tile_period(1.0 / period, 1)?;
    let grid = if ctx.integer("dimensions")? == 3 {
        synth
            .volume(n, n, n)
            .map(|v| PeriodicGrid::from_volume(&v, period))
    } else {
        synth
            .image(n, n)
            .map(|i| PeriodicGrid::from_image(&i, period))
    };
    let grid = grid.map_err(|e| invalid(ctx, "size", e))?;
    Ok(ctx.field(grid))
}

pub(crate) static WARP: NodeSpec = NodeSpec {
    name: "warp",
    family: "transformers",
    summary: "domain warp: evaluates its source at a point displaced by noises",
    doc: "source(p + s·(dx(p), dy(p), dz(p))), t passes through; dz absent leaves z alone. \
          Chain warps (or warp a warp) for the iterated form of proctex_fields::warp. \
          Perlin 1985 (turbulence-warped marble); Musgrave, Texturing and Modeling ch. 16.",
    params: &[
        ParamSpec {
            name: "source",
            kind: K::Input(InputType::Any),
            default: D::Required,
            doc: "the texture warped",
        },
        ParamSpec {
            name: "dx",
            kind: K::Input(InputType::Scalar),
            default: D::Required,
            doc: "displacement along x",
        },
        ParamSpec {
            name: "dy",
            kind: K::Input(InputType::Scalar),
            default: D::Required,
            doc: "displacement along y",
        },
        ParamSpec {
            name: "dz",
            kind: K::Input(InputType::Scalar),
            default: D::Absent,
            doc: "displacement along z (none: z is not moved)",
        },
        ParamSpec {
            name: "strength",
            kind: K::Number {
                min: -1.0e6,
                max: 1.0e6,
            },
            default: D::Number(0.1),
            doc: "s, the scale of the displacement",
        },
    ],
    output: OutputRule::Widest,
    range: RangeRule::Input("source"),
    compile: compile_warp,
};

fn compile_warp(ctx: &mut NodeCtx<'_, '_>) -> Result<ValReg, GraphError> {
    let dx = ctx.input("dx")?;
    let dy = ctx.input("dy")?;
    let dz = if ctx.has("dz") {
        Some(ctx.input("dz")?.base)
    } else {
        None
    };
    let scale = ctx.number("strength")?;
    let src = ctx.points();
    let dst = ctx.alloc_points();
    ctx.emit(Op::Displace {
        src,
        by: [Some(dx.base), Some(dy.base), dz, None],
        scale,
        dst,
    });
    ctx.input_at("source", dst)
}

#[cfg(test)]
mod tests {
    fn eval(text: &str) -> Vec<f32> {
        let doc = crate::load(text, None).unwrap();
        let graph = crate::Graph::compile(&doc).unwrap();
        let out = graph.output(None).unwrap();
        (0..5)
            .map(|i| {
                let f = i as f32 * 0.173;
                out.program.eval_point([f, 0.5 - f, 0.25, 0.0])[0]
            })
            .collect()
    }

    #[test]
    fn every_new_node_compiles_and_evaluates() {
        let nodes = [
            "type = \"worley\"\noutput = \"f2_minus_f1\"\nmetric = \"minkowski\"",
            "type = \"worley\"\npoints = \"poisson\"\ndensity = 2.0\ndimensions = 2",
            "type = \"sparse_convolution\"\nkernel = \"gaussian\"\ndensity = 3.0",
            "type = \"gabor\"\nisotropic = true",
            "type = \"fourier\"\nsize = 32\nspectrum = \"band_pass\"",
            "type = \"fourier\"\nsize = 16\ndimensions = 3",
        ];
        for n in nodes {
            let text = format!(
                "format = \"proctex/1\"\nseed = 3\n[nodes.a]\n{n}\n[outputs.o]\nnode = \"a\"\n"
            );
            let v = eval(&text);
            assert!(v.iter().all(|x| x.is_finite()), "{n}: {v:?}");
            assert!(v.windows(2).any(|w| w[0] != w[1]), "{n}: constant {v:?}");
        }
    }

    #[test]
    fn warp_with_zero_strength_is_its_source() {
        let text = |s: f32| {
            format!(
                "format = \"proctex/1\"\nseed = 3\n\
                 [nodes.n]\ntype = \"perlin\"\n\
                 [nodes.w]\ntype = \"warp\"\nsource = {{ ref = \"c\" }}\n\
                 dx = {{ ref = \"n\" }}\ndy = {{ ref = \"n\" }}\nstrength = {s}\n\
                 [nodes.c]\ntype = \"worley\"\n\
                 [outputs.o]\nnode = \"w\"\n"
            )
        };
        let plain = text(0.0).replace("node = \"w\"", "node = \"c\"");
        assert_eq!(eval(&text(0.0)), eval(&plain));
        assert_ne!(eval(&text(0.5)), eval(&plain));
    }

    #[test]
    fn tileable_compiles_accept_periodic_modes_and_name_the_rest() {
        let opts = crate::compile::CompileOptions {
            tileable: true,
            ..Default::default()
        };
        let text = |node: &str| {
            format!("format = \"proctex/1\"\n[nodes.a]\n{node}\n[outputs.o]\nnode = \"a\"\n")
        };
        for node in [
            "type = \"fourier\"\nsize = 16",
            "type = \"worley\"",
            "type = \"worley\"\npoints = \"poisson\"",
            "type = \"gabor\"",
            "type = \"gabor\"\ndimensions = 3",
            "type = \"sparse_convolution\"",
        ] {
            let ok = crate::load(&text(node), None).unwrap();
            assert!(crate::Graph::compile_with(&ok, &opts).is_ok(), "{node}");
        }
        for node in [
            "type = \"fourier\"\nsize = 16\nperiod = 0.3",
            "type = \"worley\"\npoints = \"tetrahedral\"",
            "type = \"worley\"\nfrequency = 2.5",
            "type = \"gabor\"\nbandwidth = 0.1",
            "type = \"sparse_convolution\"\nfrequency = 0.5",
        ] {
            let doc = crate::load(&text(node), None).unwrap();
            let Err(e) = crate::Graph::compile_with(&doc, &opts) else {
                panic!("{node} must not claim to tile");
            };
            assert!(e.to_string().contains("tileable"), "{e}");
        }
    }

    #[test]
    fn impossible_fourier_size_is_an_error() {
        let text = "format = \"proctex/1\"\n[nodes.a]\ntype = \"fourier\"\nsize = 100\n\
                    [outputs.o]\nnode = \"a\"\n";
        let doc = crate::load(text, None).unwrap();
        let Err(e) = crate::Graph::compile(&doc) else {
            panic!("size 100 is not a power of two");
        };
        assert!(e.to_string().contains("size"), "{e}");
    }
}
