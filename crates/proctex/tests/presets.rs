//! Every embedded preset is valid, round-trips through the writer and renders.

use proctex::presets::PRESETS;

#[test]
fn every_preset_validates_round_trips_and_renders() {
    assert!(PRESETS.len() >= 4);
    for p in PRESETS {
        let doc = p.document().unwrap_or_else(|e| panic!("{}: {e}", p.name));
        assert!(!doc.description.is_empty(), "{} has no description", p.name);
        let again = proctex::parse(&doc.to_toml(), None).unwrap();
        assert_eq!(doc, again, "{} round trip", p.name);
        let g = proctex::Graph::compile(&doc).unwrap();
        for out in g.outputs() {
            let opts = proctex::output::RenderOptions {
                width: 24,
                height: 16,
                ..Default::default()
            };
            let r = proctex::output::render_output(out, &opts, &|_, _| {}).unwrap();
            assert_eq!(r.data.len(), 24 * 16 * out.program.channels());
            assert!(
                r.data.iter().all(|v| v.is_finite()),
                "{}: non-finite value",
                p.name
            );
            // Not a constant image.
            let first = r.data[0];
            assert!(
                r.data.iter().any(|v| *v != first),
                "{}.{} is flat",
                p.name,
                out.name
            );
        }
    }
}

#[test]
fn every_preset_is_far_inside_the_default_budget() {
    use proctex::graph::limits::{estimate, setup_cost};
    use proctex::graph::Budget;
    for p in PRESETS {
        let doc = p.document().unwrap();
        let graph = proctex::Graph::compile(&doc).unwrap();
        for o in &doc.outputs {
            let upper = estimate(&doc, doc.node(&o.node).unwrap());
            assert!(
                upper < Budget::DEFAULT.sample_cost / 20.0,
                "{}.{}: {upper}",
                p.name,
                o.name
            );
            // The estimate made from the document is within a factor of three of the
            // operations compiled.
            let ops = graph.output(Some(&o.name)).unwrap().program.len() as f64;
            assert!(
                (ops / 3.0..=ops * 3.0).contains(&upper),
                "{}.{}: {ops} operations, estimate {upper}",
                p.name,
                o.name
            );
        }
        let setup: f64 = doc.nodes.iter().map(|n| setup_cost(n).0).sum();
        assert!(
            setup < Budget::DEFAULT.setup_cost / 100.0,
            "{}: {setup}",
            p.name
        );
    }
}
