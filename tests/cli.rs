//! The `gearbox` binary, driven as a user would.

use crate::common::tiltrotor::K1;
use crate::common::{gearbox, json};

#[test]
fn models_json_lists_every_model_with_variants_states_and_params() {
    let v = json(&["models", "--json"]);
    let models = v["models"].as_array().unwrap();
    let names: Vec<&str> = models.iter().map(|m| m["name"].as_str().unwrap()).collect();
    assert!(
        names.contains(&"tiltrotor")
            && names.contains(&"oscillator")
            && names.contains(&"two_stage")
    );
    let tilt = models.iter().find(|m| m["name"] == "tiltrotor").unwrap();
    let variants: Vec<(&str, usize)> = tilt["variants"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| {
            (
                v["name"].as_str().unwrap(),
                v["states"].as_array().unwrap().len(),
            )
        })
        .collect();
    assert_eq!(variants, [("rigid", 3), ("compliant", 5), ("slip", 4)]);
    let params: Vec<&str> = tilt["params"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        params,
        [
            "j1", "j2", "j3", "k1", "b1", "r2", "r3", "c3", "beta", "k_mesh", "c_mesh"
        ]
    );
    let k1 = &tilt["params"][3];
    assert_eq!(k1["default"], K1);
    assert_eq!(k1["unit"], "N·m/rad");
}

#[test]
fn equations_rigid_reads_like_report_20_to_22() {
    let (code, out, _) = gearbox(&["equations", "tiltrotor", "--variant", "rigid"]);
    assert_eq!(code, 0);
    assert!(out.contains("q1' = (tm - k1*q2 - b1*q1)/j1"), "{out}");
    assert!(out.contains("q2' = q1 - rho_gear2*q3"), "{out}");
    assert!(out.contains("rho_gear2 = r3/r2"), "{out}");
    assert!(out.contains("M_gear3 = j2*rho_gear2^2 + j3"), "{out}");
    assert!(
        out.contains("q3' = (rho_gear2*k1*q2 - (c3*q3 + beta*q3.powi(3)))/M_gear3"),
        "{out}"
    );
    let v = json(&["equations", "tiltrotor", "--variant", "rigid", "--json"]);
    assert_eq!(
        v["states"],
        serde_json::json!(["speed(input)", "deflection(shaft)", "speed(gear3)"])
    );
    assert_eq!(v["equations"].as_array().unwrap().len(), 3);
    let v = json(&["equations", "tiltrotor", "--variant", "compliant", "--json"]);
    assert_eq!(v["equations"].as_array().unwrap().len(), 5);
}

#[test]
fn user_mistakes_are_one_line_and_exit_2() {
    for args in [
        &["equations", "tiltrotor", "--variant", "stiff"][..],
        &["equations", "helicopter"],
        &["frobnicate"],
        &["models", "--jsn"],
    ] {
        let (code, out, err) = gearbox(args);
        assert_eq!(code, 2, "{args:?}: {out}{err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("gearbox: "), "{err}");
    }
}
