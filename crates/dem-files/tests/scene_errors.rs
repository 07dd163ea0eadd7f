//! A scene file's errors name the file, the line and column, and the field.

use dem_files::scene::{DEFAULT_SCENE, find_field, parse_scene};

#[test]
fn an_invalid_value_is_reported_with_its_line_and_column() {
    let text = DEFAULT_SCENE.replace("poisson_ratio: 0.3, friction", "poisson_ratio: 0.7, friction");
    let error = parse_scene(&text, "scene.ron").unwrap_err().to_string();
    let line = text.lines().position(|l| l.contains("poisson_ratio: 0.7")).unwrap() + 1;
    assert!(error.starts_with(&format!("scene.ron:{line}:")), "{error}");
    assert!(error.contains("`contact.poisson_ratio` is 0.7, but it must be in (-1, 0.5)"), "{error}");
}

#[test]
fn an_unknown_field_is_refused_with_its_position() {
    let text = DEFAULT_SCENE.replace("impact_speed: 1.0,", "impact_sped: 1.0,");
    let error = parse_scene(&text, "scene.ron").unwrap_err().to_string();
    let line = text.lines().position(|l| l.contains("impact_sped")).unwrap() + 1;
    assert!(error.starts_with(&format!("scene.ron:{line}:")), "{error}");
    assert!(error.contains("impact_sped"), "{error}");
}

#[test]
fn a_malformed_file_is_refused_with_its_position() {
    let error = parse_scene("TwoRodCollision((rod: (spheres: 6,", "bad.ron").unwrap_err().to_string();
    assert!(error.starts_with("bad.ron:1:"), "{error}");
}

#[test]
fn a_nested_field_is_located_after_its_section() {
    let text = "a: (x: 1),\nmodel: (\n  x: 2)";
    assert_eq!(find_field(text, "model.x"), Some((3, 3)));
    assert_eq!(find_field(text, "x"), Some((1, 5)));
}
