//! `proof shade` end to end: a good document and every malformed-input case. Each bad input must
//! exit with status 1 (an error, not a panic's 101) and a message naming what and where.

use std::io::Write;
use std::process::{Command, Stdio};

fn proof(args: &[&str], stdin: &str) -> (i32, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_proof"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(stdin.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

const LIGHTS: &str = r#"[{"type": "ambient", "intensity": [0.25, 0.25, 0.25]},
  {"type": "directional", "direction": [0, 0, 3], "intensity": [1, 0.5, 0]}]"#;

fn doc(processor: &str, lights: &str, objects: &str) -> String {
    format!(
        r#"{{"processor": "{processor}", "lights": {lights}, "pixels": [{{"objects": [{objects}]}}]}}"#
    )
}

const SURFACE: &str = r#"{"normal": [0, 0, 0.5], "point": [0, 0, 0], "ka": [1, 1, 1], "kd": [0.5, 0.5, 0.5], "ks": [0, 0, 0], "m": 1}"#;

#[test]
fn shades_a_document_exactly() {
    // Simple processor, N = 0.5 z, L = z: ambient 0.25 * 1 + diffuse 0.5 * 0.5 * (1, 0.5, 0)
    // = (0.5, 0.375, 0.25) -> raw (2048, 1536, 1024) of 4096, exactly representable.
    let (code, out, err) = proof(&["shade"], &doc("simple", LIGHTS, SURFACE));
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let o = &v["pixels"][0]["objects"][0];
    assert_eq!(o["exact_raw"], serde_json::json!([2048, 1536, 1024]));
    assert_eq!(o["exact"], serde_json::json!([0.5, 0.375, 0.25]));
    let f: Vec<f64> = serde_json::from_value(o["float"].clone()).unwrap();
    for (got, want) in f.iter().zip([0.5, 0.375, 0.25]) {
        assert!((got - want).abs() < 1e-12);
    }
}

#[test]
fn shadow_polygons_produce_no_output_and_shadow_their_light() {
    let objects = format!(r#"{{"shadow": {{"light": 1, "opens": true}}}}, {SURFACE}"#);
    let (code, out, err) = proof(&["shade"], &doc("simple", LIGHTS, &objects));
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let objs = v["pixels"][0]["objects"].as_array().unwrap();
    assert_eq!(objs.len(), 1);
    // ambient only: 0.25
    assert_eq!(objs[0]["exact_raw"], serde_json::json!([1024, 1024, 1024]));
    assert_eq!(objs[0]["float"], serde_json::json!([0.25, 0.25, 0.25]));
}

#[test]
fn the_prepared_stream_meets_the_contract() {
    let objects = format!(r#"{{"shadow": {{"light": 1, "opens": true}}}}, {SURFACE}"#);
    let p =
        proof_cli::shade::prepare(doc("simple", LIGHTS, &objects).as_bytes(), "doc.json").unwrap();
    p.stream.check(&p.profile.formats).unwrap();
    assert_eq!(p.stream.commands.len(), 2 + 1 + 1 + 1 + 2);
}

#[track_caller]
fn refused(input: &str, needles: &[&str]) {
    let (code, _, err) = proof(&["shade"], input);
    assert_eq!(code, 1, "exit status for {input}: {err}");
    for n in needles {
        assert!(err.contains(n), "error {err:?} should mention {n:?}");
    }
}

#[test]
fn bad_json_names_line_and_column() {
    refused(
        "{\"processor\": \"simple\",\n \"lights\": [,]}",
        &["<stdin>", "line 2"],
    );
}

#[test]
fn nan_is_refused() {
    // JSON has no NaN literal: the parser refuses it where it stands.
    refused(
        &doc(
            "simple",
            LIGHTS,
            &SURFACE.replace("[0, 0, 0.5]", "[0, NaN, 0.5]"),
        ),
        &["line 2", "expected value"],
    );
}

#[test]
fn unknown_light_type() {
    refused(
        &doc(
            "simple",
            r#"[{"type": "area", "intensity": [1, 1, 1]}]"#,
            "",
        ),
        &["lights[0]", "area"],
    );
}

#[test]
fn unknown_processor() {
    refused(&doc("fancy", LIGHTS, ""), &["processor", "fancy"]);
}

#[test]
fn unknown_field() {
    refused(
        &doc(
            "simple",
            LIGHTS,
            &SURFACE.replace("\"m\"", "\"shininess\": 3, \"m\""),
        ),
        &["pixels[0].objects[0]", "shininess"],
    );
}

#[test]
fn out_of_range_coefficient() {
    refused(
        &doc(
            "simple",
            LIGHTS,
            &SURFACE.replace("\"kd\": [0.5, 0.5, 0.5]", "\"kd\": [0.5, 1.5, 0.5]"),
        ),
        &["pixels[0].objects[0].kd[1]", "1.5"],
    );
}

#[test]
fn out_of_range_intensity() {
    refused(
        &doc(
            "simple",
            r#"[{"type": "ambient", "intensity": [0, -1, 0]}]"#,
            "",
        ),
        &["lights[0].intensity[1]", "-1"],
    );
}

#[test]
fn fractional_exponent() {
    refused(
        &doc("simple", LIGHTS, &SURFACE.replace("\"m\": 1", "\"m\": 2.5")),
        &["objects[0].m", "integer"],
    );
}

#[test]
fn normal_outside_the_vector_range() {
    refused(
        &doc(
            "simple",
            LIGHTS,
            &SURFACE.replace("[0, 0, 0.5]", "[0, 0, 9]"),
        ),
        &["objects[0].normal", "9"],
    );
}

#[test]
fn point_outside_the_extent() {
    refused(
        &doc(
            "normalizing",
            LIGHTS,
            &SURFACE.replace("\"point\": [0, 0, 0]", "\"point\": [0, 2, 0]"),
        ),
        &["objects[0].point", "extent"],
    );
}

#[test]
fn positional_light_on_the_simple_processor() {
    let lights = r#"[{"type": "positional", "position": [0, 0, 1], "intensity": [1, 1, 1]}]"#;
    refused(
        &doc("simple", lights, ""),
        &["lights[0]", "positional", "without normalization"],
    );
}

#[test]
fn shadow_naming_no_light() {
    refused(
        &doc(
            "simple",
            LIGHTS,
            r#"{"shadow": {"light": 5, "opens": true}}"#,
        ),
        &["objects[0].shadow.light", "5"],
    );
    refused(
        &doc(
            "simple",
            LIGHTS,
            r#"{"shadow": {"light": 0, "opens": true}}"#,
        ),
        &["ambient"],
    );
}

#[test]
fn zero_direction() {
    refused(
        &doc(
            "simple",
            r#"[{"type": "directional", "direction": [0, 0, 0], "intensity": [1, 1, 1]}]"#,
            "",
        ),
        &["lights[0].direction", "zero"],
    );
}

#[test]
fn missing_file() {
    let (code, _, err) = proof(&["shade", "/nonexistent/doc.json"], "");
    assert_eq!(code, 1);
    assert!(err.contains("/nonexistent/doc.json"), "{err}");
}

/// Past the paper: a spot light with attenuation and a local viewer, worked by hand.
#[test]
fn spot_light_attenuation_and_local_viewer() {
    let doc = r#"{"processor": "normalizing", "highlight": "half", "viewer": [0.5, 0.5, 2.0],
 "lights": [
  {"type": "ambient", "intensity": [0.1, 0.1, 0.1]},
  {"type": "spot", "position": [0, 0, 0.9], "direction": [0, 0, -1], "exponent": 4, "cutoff": 30,
   "attenuation": [1, 0.5, 0.25], "intensity": [1, 1, 1]}],
 "pixels": [
  {"objects": [{"normal": [0, 0, 1], "point": [0, 0, 0], "ka": [1,1,1], "kd": [0.5,0.5,0.5], "ks": [0.5,0.5,0.5], "m": 10}]},
  {"objects": [{"normal": [0, 0, 1], "point": [0.8, 0, 0], "ka": [1,1,1], "kd": [0.5,0.5,0.5], "ks": [0.5,0.5,0.5], "m": 10}]}]}"#;
    let (code, out, err) = proof(&["shade"], doc);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let obj = |p: usize| &v["pixels"][p]["objects"][0];
    // On the axis, d = 0.9: q = 1 + 0.5·0.9 + 0.25·0.81 = 1.6525, the factor 1/q = 0.60514 (the
    // cone's factor is 1^4). Diffuse 0.5·0.60514 = 0.30257. E = normalize(0.5, 0.5, 2), H =
    // normalize(L + E) with L = z: N·H = 0.985611, ^10 = 0.86496, · 0.5 · 0.60514 = 0.26172.
    // With the ambient 0.1: 0.66429. The exact path within one 8-bit step (1/256).
    let want = 0.1 + 0.302_57 + 0.261_72;
    for c in 0..3 {
        let float = obj(0)["float"][c].as_f64().unwrap();
        let exact = obj(0)["exact"][c].as_f64().unwrap();
        assert!((float - want).abs() < 1e-4, "float {float} vs {want}");
        assert!(
            (exact - want).abs() < 1.0 / 256.0,
            "exact {exact} vs {want}"
        );
    }
    // At (0.8, 0, 0) the point lies outside the 30° cone (41.6° off the axis): the ambient
    // term alone, 0.1 (26/256 = 0.1016 as the 8-bit intensity encodes it).
    assert_eq!(obj(1)["exact_raw"][0].as_u64(), Some(416));
    // A local viewer with the printed highlight vector is refused, naming why.
    let printed = doc.replace(r#""highlight": "half", "#, "");
    let (code, _, err) = proof(&["shade"], &printed);
    assert_eq!(code, 1);
    assert!(
        err.contains("a local viewer takes the half vector"),
        "{err}"
    );
}

/// A spot light's exponent and direction are checked with or without a cone (cutoff 180, the
/// default, is none): OpenGL refuses a bad `GL_SPOT_EXPONENT` at any cutoff.
#[test]
fn a_spot_without_a_cone_still_refuses_a_bad_exponent() {
    let spot = |extra: &str| {
        doc(
            "normalizing",
            &format!(
                r#"[{{"type": "spot", "position": [0, 1, 0], "intensity": [1, 1, 1], {extra}}}]"#
            ),
            "",
        )
    };
    refused(
        &spot(r#""direction": [0, -1, 0], "exponent": 1e9"#),
        &["lights[0].exponent", "1000000000", "integer"],
    );
    refused(
        &spot(r#""direction": [0, -1, 0], "exponent": 2.5"#),
        &["lights[0].exponent", "2.5"],
    );
    // A zero direction is refused only where a cone uses it.
    refused(
        &spot(r#""direction": [0, 0, 0], "cutoff": 45"#),
        &["lights[0].direction", "zero vector"],
    );
    let (code, _, err) = proof(&["shade"], &spot(r#""direction": [0, 0, 0]"#));
    assert_eq!(code, 0, "{err}");
}
