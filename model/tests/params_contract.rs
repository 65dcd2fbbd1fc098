//! Parameter files and validation: a file is read (and a missing one named), and every field
//! is refused outside its range (docs/model.md §2's physical meaning: masses, lengths, density and
//! gravity strictly positive; coefficients non-negative; an even N from 2 to 64).

use batwing_model::Params;

fn refused(toml: &str, field: &str) {
    let e = Params::from_toml_str(toml).expect_err(toml).to_string();
    assert!(e.contains(field), "{toml}: {e}");
}

#[test]
fn zero_and_negative_where_only_positive_makes_sense_are_refused() {
    for field in [
        "total_mass",
        "wing_mass",
        "body_pitch_inertia",
        "span",
        "aspect_ratio",
        "flap_amplitude",
        "air_density",
        "gravity",
    ] {
        refused(&format!("{field} = 0.0"), field);
        refused(&format!("{field} = -1.0"), field);
        refused(&format!("{field} = nan"), field);
        refused(&format!("{field} = inf"), field);
    }
    for field in [
        "pitch_amplitude",
        "lift_coefficient",
        "drag_coefficient_0",
        "drag_coefficient_2",
        "body_drag_area",
    ] {
        Params::from_toml_str(&format!("{field} = 0.0")).unwrap();
        refused(&format!("{field} = -0.01"), field);
        refused(&format!("{field} = nan"), field);
    }
}

#[test]
fn cross_field_limits_are_refused() {
    refused("wing_mass = 0.034", "wing_mass");
    Params::from_toml_str("wing_mass = 0.0339").unwrap();
    refused("shoulder_x = 0.37", "shoulder_x");
    refused("shoulder_z = -0.37", "shoulder_z");
    Params::from_toml_str("shoulder_x = 0.36\nshoulder_z = -0.36").unwrap();
    refused("flap_amplitude = 1.5708", "flap_amplitude");
    refused("pitch_amplitude = 1.5708", "pitch_amplitude");
    Params::from_toml_str("flap_amplitude = 1.57\npitch_amplitude = 1.57").unwrap();
    for n in [2, 4, 20, 64] {
        Params::from_toml_str(&format!("segments = {n}")).unwrap();
    }
    for n in [0, 1, 3, 66] {
        refused(&format!("segments = {n}"), "segments");
    }
    refused(
        "steps_per_wingbeat = 4\nshooting_intervals = 2",
        "steps_per_wingbeat",
    );
    refused("steps_per_wingbeat = 1000004", "steps_per_wingbeat");
    refused("shooting_intervals = 1", "shooting_intervals");
    refused("shooting_intervals = 7", "shooting_intervals");
    refused(
        "steps_per_wingbeat = 130\nshooting_intervals = 65",
        "shooting_intervals",
    );
    Params::from_toml_str("steps_per_wingbeat = 8\nshooting_intervals = 2").unwrap();
}

#[test]
fn a_parameter_file_is_read_and_a_missing_one_is_named() {
    let dir = std::env::temp_dir().join(format!("batwing-params-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("heavy.toml");
    std::fs::write(&path, "total_mass = 0.05\nsegments = 20\n").unwrap();
    let p = Params::from_toml_file(&path).unwrap();
    assert_eq!((p.total_mass, p.segments), (0.05, 20));
    assert_eq!(p.span, 0.36, "fields left out keep Table I");
    std::fs::write(&path, "segments = 5\n").unwrap();
    let e = Params::from_toml_file(&path).unwrap_err().to_string();
    assert!(e.contains("segments"), "{e}");
    let missing = dir.join("missing.toml");
    let e = Params::from_toml_file(&missing).unwrap_err().to_string();
    assert!(e.contains("missing.toml"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}
