//! Each processor and each command against values worked by hand from equations (1)-(5) in the
//! `paper` profile: coefficients and light intensities with 8 fraction bits (1.0 = 256), the bus
//! with 12 (1.0 = 4096), vectors with 13 (1.0 = 8192), dot products with 15 (1.0 = 32768).
//! A term is `k·I·d >> (8 + 8 + 15 - 12 = 19)`, rounded half up.

use proof_fixed::{
    AttenuationCoefficient, Coefficient, Dot, Intensity, LightIntensity, Profile, Vector,
};
use proof_shading::Pipeline;
use proof_stream::{
    Command, Header, Highlight, LightData, MaterialData, Object, ProcessorVersion, ShadowPolygon,
    Spot, Surface, FORMAT_VERSION,
};

fn header(processor: ProcessorVersion, pairs: u16) -> Header {
    Header {
        version: FORMAT_VERSION,
        profile: "paper".into(),
        processor,
        light_pairs: pairs,
    }
}

fn v(x: i32, y: i32, z: i32) -> Vector {
    Vector::from_raw([x, y, z])
}

fn li(x: u16) -> [LightIntensity; 3] {
    [LightIntensity(x); 3]
}

fn co(x: u16) -> [Coefficient; 3] {
    [Coefficient(x); 3]
}

fn surface(normal: Vector, point: Vector, ka: u16, kd: u16, ks: u16, m: u16) -> Command {
    Command::Object(Object::Surface(Surface {
        normal,
        point,
        material: MaterialData {
            ka: co(ka),
            kd: co(kd),
            ks: co(ks),
            m,
        },
        tag: 7,
    }))
}

fn shadow(light: u16, opens: bool) -> Command {
    Command::Object(Object::Shadow(ShadowPolygon {
        light,
        opens,
        tag: 0,
    }))
}

const Z: Vector = Vector([
    proof_fixed::VecComp(0),
    proof_fixed::VecComp(0),
    proof_fixed::VecComp(8192),
]);

fn directional(i: u16, l: Vector, h: Vector) -> LightData {
    LightData::Directional {
        intensity: li(i),
        direction: l,
        highlight: h,
    }
}

/// Shade a list of commands (after frame/scanline) and return the red channel of each output.
fn run(processor: ProcessorVersion, pairs: u16, cmds: &[Command]) -> (Vec<u32>, Pipeline) {
    let profile = Profile::default_profile();
    let mut p = Pipeline::new(&header(processor, pairs), &profile);
    let mut out = Vec::new();
    for c in [Command::NewFrame, Command::NewScanline].iter().chain(cmds) {
        if let Some(s) = p.command(c) {
            out.push(s.intensity[0].0);
        }
    }
    (out, p)
}

#[test]
fn ambient_processor_computes_ka_ia() {
    // k_a = 0.5 (128), I_a = 0.25 (64): 128 * 64 * 32768 >> 19 = 512 = 0.125 * 4096
    for version in [ProcessorVersion::Simple, ProcessorVersion::Normalizing] {
        let cmds = [
            Command::Define {
                slot: 0,
                light: LightData::Ambient {
                    intensity: li(64),
                    viewer: None,
                },
            },
            Command::NewPixel,
            surface(Z, Vector::ZERO, 128, 0, 0, 1),
        ];
        assert_eq!(run(version, 0, &cmds).0, vec![512]);
    }
}

#[test]
fn directional_diffuse_hand_value() {
    // L = (0, 0.6, 0.8) -> raw (0, 4915, 6554); N = z (8192): N·L = 8192 * 6554 = 2^13 * 6554,
    // rounded from 26 to 15 fraction bits: 6554 * 4 = 26216. k_d = I = 1.0:
    // 256 * 256 * 26216 >> 19 = 3277 (0.8 * 4096 = 3276.8).
    let cmds = [
        Command::Define {
            slot: 1,
            light: directional(256, v(0, 4915, 6554), v(0, -8192, 0)),
        },
        Command::NewPixel,
        surface(Z, Vector::ZERO, 0, 256, 256, 8),
    ];
    assert_eq!(run(ProcessorVersion::Simple, 1, &cmds).0, vec![3277]);
}

#[test]
fn directional_specular_at_the_highlight() {
    // N = H: N·H = 1, 1^m = 1 for any m: k_s·I = 0.5 * 0.75 = 0.375 -> 128 * 192 * 2^15 >> 19 = 1536
    let cmds = [
        Command::Define {
            slot: 1,
            light: directional(192, v(0, -8192, 0), Z),
        },
        Command::NewPixel,
        surface(Z, Vector::ZERO, 0, 0, 128, 200),
    ];
    assert_eq!(run(ProcessorVersion::Simple, 1, &cmds).0, vec![1536]);
}

#[test]
fn specular_power_of_a_half() {
    // N = (0, 0.5, 0.5*sqrt3)... simpler: simple processor, N = 0.5 z, H = z: d = 0.5,
    // d^2 = 0.25 -> k_s = I = 1: 0.25 * 4096 = 1024. The log/exp tables are approximations:
    // within 2 LSB of the bus here (the 64-segment tables are accurate to ~1 LSB of 2^-15).
    let cmds = [
        Command::Define {
            slot: 1,
            light: directional(256, v(0, -8192, 0), Z),
        },
        Command::NewPixel,
        surface(v(0, 0, 4096), Vector::ZERO, 0, 0, 256, 2),
    ];
    let got = run(ProcessorVersion::Simple, 1, &cmds).0[0];
    assert!((got as i64 - 1024).abs() <= 2, "{got}");
}

#[test]
fn simple_version_keeps_the_unnormalized_normal() {
    // N = 0.5 z (4096), L = z: N·L = 0.5 -> 16384 -> 256 * 256 * 16384 >> 19 = 2048 (0.5)
    let cmds = [
        Command::Define {
            slot: 1,
            light: directional(256, Z, v(0, -8192, 0)),
        },
        Command::NewPixel,
        surface(v(0, 0, 4096), Vector::ZERO, 0, 256, 0, 1),
    ];
    assert_eq!(run(ProcessorVersion::Simple, 1, &cmds).0, vec![2048]);
}

#[test]
fn normalizing_version_normalizes_n_in_processor_0() {
    // Same input; processor 0 makes N = z: N·L = 1 -> 4096 (full scale)
    let cmds = [
        Command::Define {
            slot: 1,
            light: directional(256, Z, v(0, -8192, 0)),
        },
        Command::NewPixel,
        surface(v(0, 0, 4096), Vector::ZERO, 0, 256, 0, 1),
    ];
    assert_eq!(run(ProcessorVersion::Normalizing, 1, &cmds).0, vec![4096]);
}

#[test]
fn positional_diffuse_and_printed_specular() {
    // P_p = (0, 0, 0.5), P = 0: P_p - P = (0, 0, 0.5) -> L = z, N·L = 1: k_d·I = 0.5 -> 2048.
    // E = z: E + P_p - P = (0, 0, 1.5) -> H = z, N·H = 1: k_s·I = 0.25 -> 1024. Sum 3072.
    let light = LightData::Positional {
        intensity: li(256),
        position: v(0, 0, 4096),
        eye: Z,
        highlight: Highlight::Printed,
        spot: None,
        attenuation: None,
    };
    let cmds = [
        Command::Define { slot: 1, light },
        Command::NewPixel,
        surface(Z, Vector::ZERO, 0, 128, 64, 50),
    ];
    assert_eq!(run(ProcessorVersion::Normalizing, 1, &cmds).0, vec![3072]);
}

#[test]
fn positional_diffuse_off_axis() {
    // P_p = (0, 0.3, 0.4), P = 0: L = (0, 0.6, 0.8), N = z: N·L = 0.8 -> 0.8 * 4096 = 3276.8;
    // the 1/sqrt table and roundings keep it within 2 LSB.
    let light = LightData::Positional {
        intensity: li(256),
        position: v(0, 2458, 3277),
        eye: Z,
        highlight: Highlight::Printed,
        spot: None,
        attenuation: None,
    };
    let cmds = [
        Command::Define { slot: 1, light },
        Command::NewPixel,
        surface(Z, Vector::ZERO, 0, 256, 0, 1),
    ];
    let got = run(ProcessorVersion::Normalizing, 1, &cmds).0[0];
    assert!((got as i64 - 3277).abs() <= 2, "{got}");
}

#[test]
fn shadow_counter_decides_what_is_lit() {
    // Light 1 diffuse with N = L = z gives 4096; ambient 0.25 * 1.0 gives 1024 (never shadowed).
    let define = [
        Command::Define {
            slot: 0,
            light: LightData::Ambient {
                intensity: li(64),
                viewer: None,
            },
        },
        Command::Define {
            slot: 1,
            light: directional(256, Z, v(0, -8192, 0)),
        },
        Command::Define {
            slot: 2,
            light: directional(256, v(0, -8192, 0), v(0, -8192, 0)),
        },
    ];
    let lit = surface(Z, Vector::ZERO, 256, 256, 0, 1);
    let mut cmds = define.to_vec();
    cmds.extend([
        // inside light 1's polyhedron: ambient only
        Command::NewPixel,
        shadow(1, true),
        lit,
        // opened and closed in front: lit (saturates at 1.0 with the ambient term)
        Command::NewPixel,
        shadow(1, true),
        shadow(1, false),
        lit,
        // the counter resets at new pixel: lit again
        Command::NewPixel,
        lit,
        // a shadow polygon of light 2 does not shadow light 1
        Command::NewPixel,
        shadow(2, true),
        lit,
        // eye inside a polyhedron: a closing polygon alone leaves the counter at -1: unlit
        Command::NewPixel,
        shadow(1, false),
        lit,
    ]);
    let (out, p) = run(ProcessorVersion::Normalizing, 2, &cmds);
    assert_eq!(
        out,
        vec![1024, 4096, 4096, 4096, 1024],
        "shadow polygons produce no output"
    );
    assert_eq!(
        p.saturations.intensity,
        3 * 3,
        "three lit pixels saturate, three channels each"
    );
}

#[test]
fn delete_and_redefine_take_effect_from_the_next_object() {
    // diffuse with N = L = z: I = 0.5 gives 2048, then redefined to I = 0.25 gives 1024 in the
    // same pixel, then deleted gives 0.
    let a = directional(128, Z, v(0, -8192, 0));
    let b = directional(64, Z, v(0, -8192, 0));
    let s = surface(Z, Vector::ZERO, 0, 256, 0, 1);
    let cmds = [
        Command::Define { slot: 1, light: a },
        Command::NewPixel,
        s,
        Command::Redefine { slot: 1, light: b },
        s,
        Command::Delete { slot: 1 },
        s,
        Command::NewPixel,
        s,
    ];
    assert_eq!(
        run(ProcessorVersion::Simple, 1, &cmds).0,
        vec![2048, 1024, 0, 0]
    );
}

#[test]
fn bus_saturates_and_counts() {
    // Three lights of full intensity on N = L: 3 * 4096, cut at 4096.
    let l = directional(256, Z, v(0, -8192, 0));
    let mut cmds: Vec<Command> = (1..=3)
        .map(|slot| Command::Define { slot, light: l })
        .collect();
    cmds.extend([Command::NewPixel, surface(Z, Vector::ZERO, 0, 256, 0, 1)]);
    let (out, p) = run(ProcessorVersion::Simple, 3, &cmds);
    assert_eq!(out, vec![4096]);
    assert_eq!(
        p.saturations.intensity,
        2 * 3,
        "the 2nd and 3rd light saturate each channel"
    );
}

#[test]
fn shadow_counter_saturates_instead_of_wrapping() {
    // 6-bit signed counter: at most 31. 64 opens then 64 closes: a wrapping 6-bit counter would
    // read 0 after the 64 opens; this one stays at 31, then falls to -32: unlit both times.
    let mut cmds = vec![
        Command::Define {
            slot: 1,
            light: directional(256, Z, v(0, -8192, 0)),
        },
        Command::NewPixel,
    ];
    cmds.extend(std::iter::repeat_n(shadow(1, true), 64));
    cmds.push(surface(Z, Vector::ZERO, 0, 256, 0, 1));
    let (out, p) = run(ProcessorVersion::Simple, 1, &cmds);
    assert_eq!(out, vec![0]);
    // both processors of the pair count: 33 saturating opens each
    assert_eq!(p.saturations.counter, 2 * 33);
}

#[test]
fn outputs_carry_pixel_position_and_tag() {
    let profile = Profile::default_profile();
    let mut p = Pipeline::new(&header(ProcessorVersion::Simple, 0), &profile);
    let s = surface(Z, Vector::ZERO, 0, 0, 0, 1);
    let cmds = [
        Command::NewFrame,
        Command::NewScanline,
        Command::NewPixel,
        Command::NewPixel,
        s,
        Command::NewScanline,
        Command::NewPixel,
        s,
    ];
    let out: Vec<_> = cmds
        .iter()
        .filter_map(|c| p.command(c))
        .map(|o| (o.frame, o.x, o.y, o.tag))
        .collect();
    assert_eq!(out, vec![(1, 1, 0, 7), (1, 0, 1, 7)]);
    assert_eq!(Intensity(0), Intensity::default());
}

// ---- past the paper's light model (docs/shading.md): spot cone, attenuation, local viewer ----

fn spot_light(position: Vector, cutoff: u32, s: u16, attenuation: Option<[u32; 3]>) -> LightData {
    LightData::Positional {
        intensity: li(256),
        position,
        eye: Z,
        highlight: Highlight::Printed,
        spot: Some(Spot {
            direction: v(0, 0, -8192),
            exponent: s,
            cutoff: Dot(cutoff),
        }),
        attenuation: attenuation.map(|k| k.map(AttenuationCoefficient)),
    }
}

#[test]
fn spot_cone_on_axis_off_axis_and_outside() {
    // The light at (0, 0, 0.5) shines down D = -z. At P = 0: L = z, -L·D = 1, so the factor is
    // 1^s = 1 inside any cone: k_d·I = 0.5 -> 2048, k_s·I·(N·H)^1 = 0.25 -> 1024. Sum 3072.
    let on_axis = [
        Command::Define {
            slot: 1,
            light: spot_light(v(0, 0, 4096), 28378, 10, None), // cos 30° = 0.8660 -> 28378
        },
        Command::NewPixel,
        surface(Z, Vector::ZERO, 0, 128, 64, 1),
    ];
    assert_eq!(
        run(ProcessorVersion::Normalizing, 1, &on_axis).0,
        vec![3072]
    );
    // At P = (0.5, 0, 0): L = (-0.7071, 0, 0.7071), -L·D = 0.7071 < cos 30°: outside, the
    // factor is 0 and both terms vanish (the specular one by the factor handed on).
    let mut outside = on_axis;
    outside[2] = surface(Z, v(4096, 0, 0), 0, 128, 64, 1);
    assert_eq!(run(ProcessorVersion::Normalizing, 1, &outside).0, vec![0]);
    // A 60° cone (cos = 0.5 -> 16384) and s = 2: f = 0.7071^2 = 0.5; N·L = 0.7071, so the
    // diffuse term is 0.5 · 0.7071 · 0.5 = 0.17678 -> 724.1 (k_s = 0 isolates it).
    let inside = [
        Command::Define {
            slot: 1,
            light: spot_light(v(0, 0, 4096), 16384, 2, None),
        },
        Command::NewPixel,
        surface(Z, v(4096, 0, 0), 0, 128, 0, 1),
    ];
    let got = run(ProcessorVersion::Normalizing, 1, &inside).0[0];
    assert!((got as i64 - 724).abs() <= 2, "{got}");
}

#[test]
fn attenuation_scales_both_terms_of_the_pair() {
    // d = |P_p - P| = 0.5, k = (1, 2, 0) (raw 1024, 2048, 0 with 10 fraction bits): q = 2, so
    // the factor is 0.5. Diffuse 0.5 · 1 · 0.5 = 0.25 -> 1024; specular (E + P_p - P = 1.5 z,
    // H = z) 0.25 · 1 · 0.5 -> 512; the table entries at 1.0 may sit an LSB off.
    let light = LightData::Positional {
        intensity: li(256),
        position: v(0, 0, 4096),
        eye: Z,
        highlight: Highlight::Printed,
        spot: None,
        attenuation: Some([1024, 2048, 0].map(AttenuationCoefficient)),
    };
    let cmds = [
        Command::Define { slot: 1, light },
        Command::NewPixel,
        surface(Z, Vector::ZERO, 0, 128, 64, 1),
    ];
    let (out, p) = run(ProcessorVersion::Normalizing, 1, &cmds);
    assert!((out[0] as i64 - 1536).abs() <= 2, "{}", out[0]);
    assert_eq!(p.saturations.attenuation, 0);
    // k_q = 63.99: q = 1 + 64·0.25 = 17 fits; at d = 1.5 (P_p = 1.5 z) q = 145 leaves the
    // 16-bit format (at most 63.999): it saturates, counted, and the factor is 1/64.
    let light = LightData::Positional {
        intensity: li(256),
        position: v(0, 0, 12288),
        eye: Z,
        highlight: Highlight::Printed,
        spot: None,
        attenuation: Some([1024, 0, 65535].map(AttenuationCoefficient)),
    };
    let cmds = [
        Command::Define { slot: 1, light },
        Command::NewPixel,
        surface(Z, Vector::ZERO, 0, 256, 0, 1),
    ];
    let (out, p) = run(ProcessorVersion::Normalizing, 1, &cmds);
    assert_eq!(p.saturations.attenuation, 1);
    assert!((out[0] as i64 - 4096 / 64).abs() <= 1, "{}", out[0]);
}

#[test]
fn local_viewer_normalizes_e_in_processor_0() {
    // A directional light along z, H loaded as z (an infinite viewer on the z axis): N·H = 1
    // -> k_s·I = 1.0 -> 4096. With a local viewer at (0.5, 0, 0.5) and P = 0, E = (0.7071, 0,
    // 0.7071) per object and H = normalize(L + E) = (0.3827, 0, 0.9239): N·H = 0.9239 -> 3784.4.
    let define = |viewer| Command::Define {
        slot: 0,
        light: LightData::Ambient {
            intensity: li(0),
            viewer,
        },
    };
    let dir = Command::Define {
        slot: 1,
        light: LightData::Directional {
            intensity: li(256),
            direction: Z,
            highlight: Z,
        },
    };
    let obj = surface(Z, Vector::ZERO, 0, 0, 256, 1);
    let infinite = [define(None), dir, Command::NewPixel, obj];
    assert_eq!(
        run(ProcessorVersion::Normalizing, 1, &infinite).0,
        vec![4096]
    );
    let local = [define(Some(v(4096, 0, 4096))), dir, Command::NewPixel, obj];
    let got = run(ProcessorVersion::Normalizing, 1, &local).0[0];
    assert!((got as i64 - 3784).abs() <= 3, "{got}");
}
