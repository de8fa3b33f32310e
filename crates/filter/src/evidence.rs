//! Failed image comparisons that leave evidence (as naga's snapshot tests do): the actual
//! image and a difference image written under `target/image-failures/`, both named in the
//! failure. For tests; nothing here runs in a render.

use std::path::PathBuf;

/// Where the evidence goes: the workspace's `target/image-failures/`.
pub fn failure_dir() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../target/image-failures"
    ))
}

/// Panic unless the PNG `actual` matches `expected`: byte for byte where `tolerance` is
/// `None`, else every channel of every pixel within `tolerance` 8-bit levels. On a mismatch the panic names
/// the first differing pixel and the files it wrote: `NAME-actual.png` and, where the sizes
/// agree, `NAME-diff.png` (each channel's difference times 16, saturating, so that a one-level
/// difference shows).
#[track_caller]
pub fn assert_png(name: &str, actual: &[u8], expected: &[u8], tolerance: Option<u8>) {
    if tolerance.is_none() && actual == expected {
        return;
    }
    let bytes = tolerance.is_none();
    let tolerance = tolerance.unwrap_or(0);
    let decode = |b: &[u8], what: &str| {
        image::load_from_memory(b)
            .unwrap_or_else(|e| panic!("{name}: the {what} image is no PNG: {e}"))
            .to_rgb8()
    };
    let (a, b) = (decode(actual, "actual"), decode(expected, "expected"));
    let first = (a.dimensions() == b.dimensions())
        .then(|| {
            a.enumerate_pixels().find(|(x, y, p)| {
                let q = b.get_pixel(*x, *y);
                (0..3).any(|c| p.0[c].abs_diff(q.0[c]) > tolerance)
            })
        })
        .flatten();
    let why = match first {
        _ if a.dimensions() != b.dimensions() => format!(
            "the image is {:?}, the expected one {:?}",
            a.dimensions(),
            b.dimensions()
        ),
        Some((x, y, p)) => format!(
            "pixel {x},{y} is {:?}, expected {:?} (tolerance {tolerance})",
            p.0,
            b.get_pixel(x, y).0
        ),
        None if !bytes => return,
        None => "the PNG bytes differ, every pixel agrees".into(),
    };
    // The evidence.
    let dir = failure_dir();
    let saved = std::fs::create_dir_all(&dir).and_then(|()| {
        let act = dir.join(format!("{name}-actual.png"));
        std::fs::write(&act, actual)?;
        let mut files = vec![act];
        if a.dimensions() == b.dimensions() {
            let diff = image::RgbImage::from_fn(a.width(), a.height(), |x, y| {
                let (p, q) = (a.get_pixel(x, y).0, b.get_pixel(x, y).0);
                image::Rgb([0, 1, 2].map(|c| p[c].abs_diff(q[c]).saturating_mul(16)))
            });
            let d = dir.join(format!("{name}-diff.png"));
            diff.save(&d).map_err(std::io::Error::other)?;
            files.push(d);
        }
        Ok(files)
    });
    match saved {
        Ok(files) => {
            let files: Vec<String> = files.iter().map(|f| f.display().to_string()).collect();
            panic!("{name}: {why}; see {}", files.join(" and "))
        }
        Err(e) => panic!("{name}: {why} (the evidence could not be saved: {e})"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn png(rgb: &[u8], w: u32, h: u32) -> Vec<u8> {
        let mut out = Vec::new();
        let img = image::RgbImage::from_raw(w, h, rgb.to_vec()).unwrap();
        img.write_to(&mut std::io::Cursor::new(&mut out), image::ImageFormat::Png)
            .unwrap();
        out
    }

    #[test]
    fn a_mismatch_leaves_the_actual_and_the_difference() {
        let want = png(&[10, 20, 30, 40, 50, 60], 2, 1);
        let got = png(&[10, 20, 30, 40, 52, 60], 2, 1);
        assert_png("evidence-self-test-equal", &want, &want, None);
        assert_png("evidence-self-test-within", &got, &want, Some(2));
        let e = std::panic::catch_unwind(|| assert_png("evidence-self-test", &got, &want, Some(1)))
            .unwrap_err();
        let m = e.downcast_ref::<String>().unwrap();
        assert!(
            m.contains("pixel 1,0 is [40, 52, 60], expected [40, 50, 60]"),
            "{m}"
        );
        let dir = failure_dir();
        let diff = image::open(dir.join("evidence-self-test-diff.png"))
            .unwrap()
            .to_rgb8();
        assert_eq!(diff.get_pixel(1, 0).0, [0, 32, 0]);
        assert_eq!(
            std::fs::read(dir.join("evidence-self-test-actual.png")).unwrap(),
            got
        );
        assert!(
            m.contains("evidence-self-test-actual.png") && m.contains("-diff.png"),
            "{m}"
        );
    }
}
