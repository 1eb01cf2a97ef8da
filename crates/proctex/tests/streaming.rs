//! A streamed PNG (band by band) has the same bytes as the whole-image render and write, and
//! decodes to its pixels, for grey and colour outputs, 8 and 16 bits, images of one and of
//! several deflate segments, and bands that do not divide the height.

fn pixels(path: &std::path::Path) -> (u32, u32, Vec<u8>) {
    let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut r = dec.read_info().unwrap();
    let mut buf = vec![0; r.output_buffer_size().unwrap()];
    let info = r.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

use proctex::output::{
    render_output, render_to_png_bands, render_to_png_streaming, write_output, RenderOptions,
};
use proctex::presets::PRESETS;
use proctex::tables::write::Depth;

#[test]
fn streamed_png_equals_whole_image_png() {
    let dir = tempfile::tempdir().unwrap();
    for p in PRESETS.iter().take(3) {
        let doc = p.document().unwrap();
        let g = proctex::Graph::compile(&doc).unwrap();
        for out in g.outputs() {
            // One segment; several (a 600-pixel RGB row is 1800 bytes at 8 bits: 146 rows a
            // segment).
            for (width, height, bands) in [
                (37, 23, [1, 4, 7, 23, 100]),
                (600, 300, [1, 64, 146, 147, 300]),
            ] {
                for depth in [Depth::Eight, Depth::Sixteen] {
                    let opts = RenderOptions {
                        width,
                        height,
                        tile: 5,
                        threads: Some(2),
                        depth,
                        ..Default::default()
                    };
                    let whole = dir.path().join("whole.png");
                    let streamed = dir.path().join("streamed.png");
                    let r = render_output(out, &opts, &|_, _| {}).unwrap();
                    write_output(&whole, out, r, depth).unwrap();
                    let expected = pixels(&whole);
                    let bytes = std::fs::read(&whole).unwrap();
                    render_to_png_streaming(&streamed, out, &opts, &|_, _| {}).unwrap();
                    assert_eq!(expected, pixels(&streamed), "{}", p.name);
                    assert!(bytes == std::fs::read(&streamed).unwrap(), "{}", p.name);
                    for rows in bands {
                        render_to_png_bands(&streamed, out, &opts, rows, &|_, _| {}).unwrap();
                        let got = pixels(&streamed);
                        let what =
                            format!("{} {width}x{height} {depth:?} {rows} rows/band", p.name);
                        assert_eq!(expected, got, "{what}");
                        assert!(bytes == std::fs::read(&streamed).unwrap(), "{what}");
                    }
                }
            }
        }
    }
}
