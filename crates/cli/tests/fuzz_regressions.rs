//! Every committed fuzz input — the seed corpora (`fuzz/seeds/TARGET/`) and every input a fuzz
//! run found a failure with (`fuzz/regressions/TARGET/`, kept after the fix) — through the
//! same target bodies as the fuzzer (`proof_cli::fuzz`). A panic here names the file.

use std::path::Path;

#[test]
fn every_committed_fuzz_input_is_refused_or_accepted_without_a_panic() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz");
    let mut ran = 0;
    for (name, target) in proof_cli::fuzz::TARGETS {
        for kind in ["seeds", "regressions"] {
            let dir = root.join(kind).join(name);
            let Ok(entries) = std::fs::read_dir(&dir) else {
                continue;
            };
            let mut files: Vec<_> = entries.flatten().map(|e| e.path()).collect();
            files.sort();
            for f in files.iter().filter(|f| f.is_file()) {
                let data = std::fs::read(f).unwrap();
                let r = std::panic::catch_unwind(|| target(&data));
                assert!(
                    r.is_ok(),
                    "fuzz target `{name}` panicked on {}",
                    f.display()
                );
                ran += 1;
            }
        }
    }
    assert!(
        ran >= 20,
        "only {ran} fuzz inputs found under {}",
        root.display()
    );
}
