//! `proof render --pixel`'s text, pinned: the trace moved into `proof_render::Frame::trace`
//! (shared with the explorer's inspector) and its text must stay byte for byte what the command
//! printed before. `PROOF_BLESS=1 cargo test -p proof-cli --test pixel_trace` rewrites the
//! snapshots (after a change to the object stage or the processors that moves them).

mod common;

use common::{proof, tmp};
use std::path::Path;

fn check(args: &[&str], snapshot: &str) {
    let png = tmp("pixel-trace", "out.png");
    let mut all: Vec<&str> = args.to_vec();
    let png = png.display().to_string();
    all.extend(["-o", &png]);
    let (code, out, err) = proof(&all);
    assert_eq!(code, 0, "{err}");
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(snapshot);
    if std::env::var_os("PROOF_BLESS").is_some() {
        std::fs::write(&path, &out).unwrap();
        return;
    }
    let want = std::fs::read_to_string(&path).unwrap();
    if out != want {
        let actual = tmp("pixel-trace", snapshot);
        std::fs::write(&actual, &out).unwrap();
        panic!(
            "{args:?}: the trace differs from {} (actual: {}; PROOF_BLESS=1 rewrites it)",
            path.display(),
            actual.display()
        );
    }
}

#[test]
fn pixel_trace_text_is_unchanged() {
    check(
        &[
            "render",
            "--size",
            "96x96",
            "--samples",
            "4",
            "--profile",
            "narrow",
            "--pixel",
            "40,60",
        ],
        "pixel-40-60.txt",
    );
    check(
        &[
            "render",
            "--size",
            "128x128",
            "--samples",
            "16",
            "--perspective",
            "--pixel",
            "70,80",
        ],
        "pixel-70-80.txt",
    );
}
