//! The golden model's spot cones, attenuation and local viewer against the f64 reference of
//! OpenGL 1.x's equations (docs/accuracy.md, "Past the paper's light model").

use proof_fixed::Profile;
use proof_reference::accuracy::{distribution, sample, Config};
use proof_reference::Model;
use proof_stream::{Highlight, ProcessorVersion, WorldLight};

fn config(profile: &str) -> Config {
    Config {
        profile: Profile::load(profile).unwrap(),
        processor: ProcessorVersion::Normalizing,
        highlight: Highlight::Half,
        directional: 2,
        positional: 3,
        m: (1, 128),
        samples: 20_000,
        seed: 16,
        batch: 50,
        spot: 2,
        attenuated: true,
        local_viewer: true,
    }
}

#[test]
fn spot_attenuation_and_local_viewer_within_one_8_bit_step() {
    // One 8-bit output step is 2^(intensity_bits - 8) LSB of the bus (16 in `paper`). The
    // datapath's own error with the paper's light model is about 17 LSB at the 99.9th
    // percentile for these lights (`proof accuracy --directional 2 --positional 3
    // --half-vector`); the factor's extra roundings (three dot-format products, the
    // reciprocal table) must not make it worse than that.
    let cfg = config("paper");
    let samples = sample(&cfg);
    let d = distribution(&samples, &cfg.profile);
    println!("paper, past the paper: {d:?}");
    assert!(d.p999 <= 16.0 && d.p99 <= 12.0 && d.mean <= 3.0, "{d:?}");
    // Not vacuous: the reference without the light factors (cones and attenuation dropped)
    // is far from the golden model, so the factors are exercised and agree.
    let plain = |l: &WorldLight| match *l {
        WorldLight::Positional {
            position,
            intensity,
            ..
        } => WorldLight::point(position, intensity),
        other => other,
    };
    let model = Model {
        eye: [0.0, 0.0, 1.0],
        highlight: Highlight::Half,
        normalize: true,
        viewer: Some([0.6, 1.2, 2.5]),
    };
    let one = 4096.0;
    let mut far = 0usize;
    for s in &samples {
        let lights: Vec<WorldLight> = s.lights.iter().map(plain).collect();
        let lit = vec![true; lights.len()];
        let f = model.shade(&s.surface, &lights, &lit);
        let e = (0..3)
            .map(|c| (s.exact[c] - f[c].clamp(0.0, 1.0)).abs() * one)
            .fold(0.0, f64::max);
        far += (e > 64.0) as usize;
    }
    assert!(
        far > samples.len() / 10,
        "only {far} samples depend on the factors"
    );
    // And without the local viewer (the constant E): the highlights move.
    let infinite = Model {
        viewer: None,
        ..model
    };
    let moved = samples
        .iter()
        .filter(|s| {
            let lit = vec![true; s.lights.len()];
            let f = infinite.shade(&s.surface, &s.lights, &lit);
            (0..3).any(|c| (s.exact[c] - f[c].clamp(0.0, 1.0)).abs() * one > 64.0)
        })
        .count();
    assert!(
        moved > samples.len() / 100,
        "only {moved} samples see the local viewer"
    );
}

#[test]
fn every_profile_stays_near_its_own_error_with_the_paper_s_lights() {
    // Each profile against its own figure for the paper's light model on the same lights
    // (the factors only scale terms down): at most 1.25 times that 99.9th percentile.
    for name in ["paper", "wide", "narrow"] {
        let past = config(name);
        let paper_model = Config {
            spot: 0,
            attenuated: false,
            local_viewer: false,
            ..config(name)
        };
        let a = distribution(&sample(&past), &past.profile);
        let b = distribution(&sample(&paper_model), &past.profile);
        println!("{name}: past {a:?}\n{name}: paper's lights {b:?}");
        assert!(a.p999 <= 1.25 * b.p999, "{name}: {a:?} vs {b:?}");
    }
}
