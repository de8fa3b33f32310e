//! Side-by-side crops for the docs: the same rectangle of each input PNG, enlarged by
//! nearest neighbour, joined left to right with a 4-pixel gap.
//!
//! `cargo run --release -p proof-cli --example crop -- OUT.png X,Y,W,H ZOOM IN.png...`
//! (`X,Y,W,H` in the first input's pixels; an input of another size is cropped at the same
//! place scaled to its size).

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 4 {
        eprintln!("usage: crop OUT.png X,Y,W,H ZOOM IN.png...");
        std::process::exit(2);
    }
    let r: Vec<u32> = args[1].split(',').map(|v| v.parse().unwrap()).collect();
    let zoom: u32 = args[2].parse().unwrap();
    let inputs: Vec<image::RgbImage> = args[3..]
        .iter()
        .map(|f| {
            image::open(f)
                .unwrap_or_else(|e| panic!("{f}: {e}"))
                .to_rgb8()
        })
        .collect();
    let (w0, _) = inputs[0].dimensions();
    let (cw, ch) = (r[2] * zoom, r[3] * zoom);
    let gap = 4;
    let n = inputs.len() as u32;
    let mut out = image::RgbImage::from_pixel(n * cw + (n - 1) * gap, ch, image::Rgb([255; 3]));
    for (k, img) in inputs.iter().enumerate() {
        let s = img.width() as f64 / w0 as f64;
        for y in 0..ch {
            for x in 0..cw {
                let sx = ((r[0] as f64 + (x as f64 + 0.5) / zoom as f64) * s) as u32;
                let sy = ((r[1] as f64 + (y as f64 + 0.5) / zoom as f64) * s) as u32;
                let p = *img.get_pixel(sx.min(img.width() - 1), sy.min(img.height() - 1));
                out.put_pixel(k as u32 * (cw + gap) + x, y, p);
            }
        }
    }
    out.save(&args[0]).unwrap();
}
