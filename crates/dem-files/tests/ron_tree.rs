//! The RON syntax tree: positions of values, paths through it, printing back, and malformed text.

use dem_files::ron_tree::{Kind, find, parse, set};

#[test]
fn find_gives_where_a_path_was_written() {
    let text = "Scene((\n  walls: [\n    (shape: A),\n    (shape: B(x: 1), motion: Some(C)),\n  ],\n))";
    let root = parse(text).unwrap();
    let at = |path| find(&root, path).map(|span| span.line_column(text));
    assert_eq!(at("walls.1.shape"), Some((4, 13)));
    assert_eq!(at("walls.1.shape.B.x"), Some((4, 18)));
    assert_eq!(at("walls.1.motion"), Some((4, 30)));
    assert_eq!(at("walls.0.shape"), Some((3, 13)));
    assert_eq!(at("walls.2.shape"), None);
    assert_eq!(at("floor"), None);
    let text = "Scene((model: Flexible((youngs_modulus: 1e8))))";
    let root = parse(text).unwrap();
    assert_eq!(find(&root, "model.youngs_modulus").map(|s| s.line_column(text)), Some((1, 41)));
}

const SCENE: &str = "#![enable(implicit_some)]\n// a comment\nShearFlow((\n    rod: (spheres: 6, d: 1.0e-3),\n    \
                     model: Flexible((youngs_modulus: 1e8, damping_ratio: 0.0)), /* here */\n    law: Some(Viscous(0.1)),\n    \
                     edges: RodLengths(2.0, 2.0, 2.0), name: \"a, b\", list: [1, -2.5e-3,],\n))";

#[test]
fn a_value_prints_back_to_the_same_value() {
    let node = parse(SCENE).unwrap();
    let printed = node.to_string();
    assert_eq!(
        printed,
        "ShearFlow((rod: (spheres: 6, d: 1.0e-3), model: Flexible((youngs_modulus: 1e8, damping_ratio: 0.0)), law: \
         Some(Viscous(0.1)), edges: RodLengths(2.0, 2.0, 2.0), name: \"a, b\", list: [1, -2.5e-3]))"
    );
    assert_eq!(parse(&printed).unwrap().to_string(), printed);
}

#[test]
fn spans_give_the_line_and_column_of_a_value() {
    let node = parse(SCENE).unwrap();
    let Kind::Tuple(_, items) = &node.kind else { panic!() };
    let Kind::Struct(_, fields) = &items[0].kind else { panic!() };
    let model = &fields.iter().find(|(n, _)| n == "model").unwrap().1;
    assert_eq!(model.span.line_column(SCENE), (5, 12));
    assert_eq!(&SCENE[model.span.start..model.span.end], "Flexible((youngs_modulus: 1e8, damping_ratio: 0.0))");
}

#[test]
fn paths_go_through_fields_variants_options_and_indices() {
    let mut node = parse(SCENE).unwrap();
    let number = |text: &str| parse(text).unwrap();
    set(&mut node, "ShearFlow.model.Flexible.youngs_modulus", number("1e9")).unwrap();
    set(&mut node, "0.law.Viscous", number("0.3")).unwrap();
    set(&mut node, "0.edges.RodLengths.1", number("4.0")).unwrap();
    set(&mut node, "0.list.1", number("7")).unwrap();
    set(&mut node, "0.rod.density", number("2500.0")).unwrap();
    let printed = node.to_string();
    assert!(printed.contains("Flexible((youngs_modulus: 1e9, damping_ratio: 0.0))"), "{printed}");
    assert!(printed.contains("law: Some(Viscous(0.3))"), "{printed}");
    assert!(printed.contains("RodLengths(2.0, 4.0, 2.0)"), "{printed}");
    assert!(printed.contains("list: [1, 7]"), "{printed}");
    assert!(printed.contains("rod: (spheres: 6, d: 1.0e-3, density: 2500.0)"), "{printed}");
}

#[test]
fn a_path_the_base_cannot_hold_is_refused_saying_what_is_there() {
    let mut node = parse(SCENE).unwrap();
    let value = parse("1").unwrap();
    let error = set(&mut node, "0.model.Rigid.x", value.clone()).unwrap_err().to_string();
    assert!(error.contains("`0.model` has no `Rigid` (it is `Flexible` with 1 item(s))"), "{error}");
    let error = set(&mut node, "0.rood.spheres", value.clone()).unwrap_err().to_string();
    assert!(error.contains("`0` has no field `rood`"), "{error}");
    assert!(error.contains("`rod`, `model`"), "{error}");
    let error = set(&mut node, "0.list.5", value.clone()).unwrap_err().to_string();
    assert!(error.contains("it has 2 items"), "{error}");
    assert!(set(&mut node, "0..rod", value).is_err());
}

#[test]
fn malformed_text_is_refused_at_its_position() {
    let error = parse("A((x: 1, y 2))").unwrap_err();
    assert_eq!(error.at, 11);
    assert!(error.message.starts_with("expected `:` after the field name"), "{}", error.message);
    assert!(parse("[1, 2").is_err());
    assert!(parse("\"open").is_err());
    assert!(parse("(x: 1) trailing").is_err());
}
