//! Files named by the page are read only from inside the scene's folder (docs/explore.md).

use proof_explore::Explorer;

#[test]
fn profile_files_outside_the_scene_folder_are_refused() {
    // A scene folder with a profile file, a link out of the folder and the scene.
    let dir = std::env::temp_dir().join(format!("proof-explore-paths-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    std::fs::write(dir.join("mine.toml"), proof_fixed::profile::BUILTIN[1].1).unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink("/etc", dir.join("sub/out")).unwrap();
    let scene = dir.join("scene.toml");
    std::fs::write(
        &scene,
        "[camera]\neye = [0, 0, 3]\ntarget = [0, 0, 0]\n[image]\nwidth = 32\nheight = 32\n[[light]]\ntype = \"ambient\"\nintensity = [0.5, 0.5, 0.5]\n[[object]]\nmesh = \"builtin:cube\"\n",
    )
    .unwrap();
    let ex = Explorer::open(Some(&scene)).unwrap();
    let mut v = ex.initial_view(32);
    // A profile file inside the folder serves.
    v.profile = "mine.toml".into();
    assert!(ex.png(&v).unwrap().starts_with(b"\x89PNG"));
    // Outside: absolute, `..`, and a link that resolves outside.
    for p in [
        "/etc/hostname",
        "../x.toml",
        "sub/../../x.toml",
        "sub/out/hostname",
    ] {
        v.profile = p.into();
        let e = ex.png(&v).unwrap_err().0;
        if cfg!(unix) || !p.starts_with("sub/out") {
            assert!(e.contains("leaves the scene's folder"), "{p}: {e}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
