//! Bad vessel files are refused with the file, line and field: syntax,
//! unknown keys, impossible dimensions, unknown categories, and a
//! component placed off the hull.

use roview_vessel::Vessel;

const GOOD: &str = r#"name = "test-boat"
[hull]
length_m = 20.0
beam_m = 5.0
draft_m = 1.5
depth_m = 3.0
block_coefficient = 0.5
[[component]]
name = "Plating"
category = "hull"
position = "auto"
capture_radius_m = 2.0
base_points = 50
"#;

fn error_of(text: &str) -> roview_vessel::LocatedError {
    Vessel::from_toml(text, "boat.toml").expect_err("must be refused")
}

#[test]
fn a_minimal_vessel_builds() {
    let v = Vessel::from_toml(GOOD, "boat.toml").unwrap();
    assert_eq!(v.points.len(), 1);
    assert!(v.hull.is_closed_and_consistent());
}

#[test]
fn each_mistake_names_its_line_and_field() {
    let cases: Vec<(String, usize, &str)> = vec![
        (
            GOOD.replace("beam_m = 5.0", "beam_m = 5.0\ncolour = \"red\""),
            5,
            "hull.colour",
        ),
        (GOOD.replace("[hull]", "[hull"), 2, "hull"),
        (
            GOOD.replace("draft_m = 1.5", "draft_m = 3.5"),
            6,
            "hull.depth_m",
        ),
        (
            GOOD.replace("block_coefficient = 0.5", "block_coefficient = 1.4"),
            7,
            "hull.block_coefficient",
        ),
        (
            GOOD.replace("category = \"hull\"", "category = \"funnel\""),
            10,
            "component[0].category",
        ),
        (
            GOOD.replace("position = \"auto\"", "position = [1.0, 2.0]"),
            11,
            "component[0].position",
        ),
        (
            GOOD.replace("base_points = 50", "base_points = -5"),
            13,
            "component[0].base_points",
        ),
        (
            GOOD.replace("name = \"test-boat\"", "name = \"test boat!\""),
            1,
            "name",
        ),
    ];
    for (text, line, field) in cases {
        let e = error_of(&text);
        assert_eq!((e.line, e.field.as_str()), (line, field), "{e}");
        assert!(e.to_string().starts_with(&format!("boat.toml:{line}:")));
    }
}

#[test]
fn a_component_off_the_hull_is_an_error() {
    let text = GOOD.replace("position = \"auto\"", "position = [0.0, -1.0, 9.0]");
    let e = error_of(&text);
    assert_eq!(
        (e.line, e.field.as_str()),
        (11, "component[0].position"),
        "{e}"
    );
    assert!(e.message.contains("off the hull"), "{e}");
    // On the plating it is accepted.
    let v = Vessel::from_toml(
        &GOOD.replace("position = \"auto\"", "position = [0.0, -0.7, 2.5]"),
        "boat.toml",
    );
    assert!(v.is_ok(), "{:?}", v.err());
}
