//! Chunks of an image (`output::render_rect`) carry the bits of the whole render: the
//! basis of Dask chunks and Zarr shards.

use proctex::output::{render_output, render_rect, RenderOptions};

#[test]
fn uneven_chunks_reassemble_the_whole_render_bit_for_bit() {
    for preset in ["marble", "pebbles", "clouds"] {
        let doc = proctex::presets::find(preset).unwrap().document().unwrap();
        let g = proctex::Graph::compile(&doc).unwrap();
        for o in g.outputs() {
            let opts = RenderOptions {
                width: 37,
                height: 29,
                window: [-0.5, 0.25, 1.75, 1.5],
                t: 0.75,
                ..RenderOptions::default()
            };
            let whole = render_output(o, &opts, &|_, _| {}).unwrap();
            let c = whole.channels;
            let mut assembled = vec![f32::NAN; whole.data.len()];
            for (cs, rs) in [((0, 20), (0, 11)), ((20, 37), (0, 11)), ((0, 37), (11, 29))] {
                let r = render_rect(o, &opts, [cs.0, rs.0, cs.1, rs.1]).unwrap();
                assert_eq!((r.width, r.height), (cs.1 - cs.0, rs.1 - rs.0));
                for (k, row) in r.data.chunks(r.width * c).enumerate() {
                    let at = ((rs.0 + k) * 37 + cs.0) * c;
                    assembled[at..at + row.len()].copy_from_slice(row);
                }
            }
            let bits = |v: &[f32]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&assembled), bits(&whole.data), "{preset}/{}", o.name);
        }
    }
    let doc = proctex::presets::find("marble")
        .unwrap()
        .document()
        .unwrap();
    let g = proctex::Graph::compile(&doc).unwrap();
    let o = g.output(None).unwrap();
    let opts = RenderOptions::default();
    assert!(render_rect(o, &opts, [0, 0, 0, 4]).is_err());
    assert!(render_rect(o, &opts, [0, 0, 513, 4]).is_err());
}
