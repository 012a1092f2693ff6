//! A scenario's robot from its URDF: the planar 2R example is the paper's robot, and every
//! way a URDF differs from the paper's arm (or cannot be read) is refused naming the joint
//! or link, with exit 2 and nothing written.

mod common;

use std::path::{Path, PathBuf};

use elsync::model::RobotParams;
use elsync::sim::scenario::Scenario;
use elsync::urdf::robot_params;

fn arms() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/arms")
}

fn planar_2r() -> String {
    std::fs::read_to_string(arms().join("planar_2r.urdf")).unwrap()
}

/// The paper's 2R URDF with `old` replaced by `new` (which must occur), written to a fresh
/// file; the error of reading it.
fn refusal(name: &str, old: &str, new: &str) -> String {
    let text = planar_2r();
    assert!(text.contains(old), "{old}");
    refusal_text(name, &text.replacen(old, new, 1))
}

#[test]
fn the_planar_2r_example_is_the_papers_robot_exactly() {
    // exact: every number of the URDF is the paper's and the reading uses them as written
    let robot = robot_params(&arms().join("planar_2r.urdf"), 9.8).unwrap();
    assert_eq!(robot, RobotParams::paper());
}

#[test]
fn the_urdf_scenario_resolves_relative_to_its_file() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/urdf_scenario.json");
    let scenario = Scenario::read(&file).unwrap();
    assert_eq!(scenario.robot, RobotParams::paper());
    assert_eq!(scenario, Scenario::default());
}

#[test]
fn a_urdf_can_be_any_robot_slot_with_its_own_gravity() {
    let path = arms().join("planar_2r.urdf");
    let text = format!(
        r#"{{"robots": {{"2": {{"urdf": {p:?}, "g": 3.5}}}}, "leader": {{"robot": {{"urdf": {p:?}}}}},
            "controller_robots": {{"3": {{"urdf": {p:?}, "g": 9.0}}}}}}"#,
        p = path.display().to_string()
    );
    let scenario = Scenario::parse(&text, Path::new("")).unwrap();
    let with_g = |g| RobotParams {
        g,
        ..RobotParams::paper()
    };
    assert_eq!(scenario.robots["2"], with_g(3.5));
    assert_eq!(scenario.leader.robot, Some(RobotParams::paper()));
    assert_eq!(scenario.controller_robots["3"], with_g(9.0));
    scenario.prepare().unwrap();
}

#[test]
fn arms_that_are_not_the_papers_are_refused_naming_the_element() {
    let cases = [
        (
            "prismatic",
            r#"type="revolute""#,
            r#"type="prismatic""#,
            "joint 'shoulder': is prismatic",
        ),
        (
            "offset",
            r#"<origin xyz="0.15 0 0""#,
            r#"<origin xyz="0.15 0 0.01""#,
            "link 'link2': centre of mass is 0.01",
        ),
        (
            "reversed",
            r#"<axis xyz="0 -1 0"/>"#,
            r#"<axis xyz="0 1 0"/>"#,
            "joint 'elbow': axis is not parallel",
        ),
        (
            "no_tool",
            r#"type="fixed""#,
            r#"type="floating""#,
            "joint 'tool_mount': joint type 'floating'",
        ),
        ("not_xml", "</robot>", "</robo>", "not XML"),
        (
            "branch",
            r#"<parent link="link1"/>"#,
            r#"<parent link="base"/>"#,
            "not a serial chain",
        ),
    ];
    for (name, old, new, message) in cases {
        let e = refusal(name, old, new);
        assert!(e.contains(message), "{name}: {e}");
        assert!(
            e.contains(&format!("{name}.urdf:")),
            "{name}: the file is named: {e}"
        );
    }
}

#[test]
fn a_moving_link_without_inertial_is_refused() {
    let text = planar_2r();
    let (start, end) = (
        text.find("<inertial>").unwrap(),
        text.find("</inertial>").unwrap(),
    );
    let e = refusal_text(
        "massless",
        &format!("{}{}", &text[..start], &text[end + 11..]),
    );
    assert!(
        e.contains("massless.urdf:5:3: link 'link1': moving link without <inertial>"),
        "{e}"
    );
}

#[test]
fn vertical_axes_and_lowering_axes_are_refused() {
    let text = planar_2r();
    for (name, axis, message) in [
        ("vertical", "0 0 1", "axis is not horizontal"),
        ("lowering", "0 1 0", "positive q1 lowers link 1"),
    ] {
        let e = refusal_text(
            name,
            &text.replace(
                r#"<axis xyz="0 -1 0"/>"#,
                &format!(r#"<axis xyz="{axis}"/>"#),
            ),
        );
        assert!(
            e.contains("joint 'shoulder'") && e.contains(message),
            "{name}: {e}"
        );
    }
}

/// The error of reading URDF text `text` from a fresh file `NAME.urdf`.
fn refusal_text(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("elsync-urdf-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join(format!("{name}.urdf"));
    std::fs::write(&file, text).unwrap();
    let e = robot_params(&file, 9.8).unwrap_err().to_string();
    let _ = std::fs::remove_dir_all(&dir);
    e
}

#[test]
fn three_joint_arms_are_refused_with_their_joints() {
    let e = robot_params(&arms().join("scara.urdf"), 9.8)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains(r#"3 moving joints ["shoulder", "elbow", "quill"]"#),
        "{e}"
    );
}

#[test]
fn simulate_with_a_bad_urdf_exits_2_and_writes_nothing() {
    let dir = std::env::temp_dir().join(format!("elsync-urdf-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scenario = dir.join("s.json");
    std::fs::write(&scenario, r#"{"robot": {"urdf": "s.json"}}"#).unwrap();
    let out = dir.join("out");
    let (code, _, err) = common::cli::elsync(&[
        "simulate",
        "--scenario",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("scenario field `robot.urdf`") && err.contains("s.json:1:1: (file): not XML"),
        "{err}"
    );
    assert!(!out.exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_sweep_over_a_urdf_robot_expands_and_its_cells_carry_the_parameters() {
    let dir = std::env::temp_dir().join(format!("elsync-urdf-sweep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(arms().join("planar_2r.urdf"), dir.join("arm.urdf")).unwrap();
    let spec = dir.join("spec.json");
    std::fs::write(
        &spec,
        r#"{"base": {"robot": {"urdf": "arm.urdf"}, "horizon": 0.5},
            "axes": [{"path": "robot.m2", "values": [0.4, 0.8]}], "sampling": {"kind": "grid"}}"#,
    )
    .unwrap();
    let expansion = elsync::sweep::expand::Expansion::read(&spec).unwrap();
    let cell = expansion.cell(1).unwrap();
    let robot = cell.prepared().unwrap().scenario().robot;
    assert_eq!(
        robot,
        RobotParams {
            m2: 0.8,
            ..RobotParams::paper()
        }
    );
    let _ = std::fs::remove_dir_all(&dir);
}
