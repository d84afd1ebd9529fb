//! Bad spatial scenario input is refused with the file, the line and the key, and what is
//! allowed (issue 14's keys: `[plant] model`, the spatial parameters, `[initial]`'s pose,
//! `[controller.heading]`, `[heading]`, `[path]`, open-loop wheel torques).

use twip_sim::Scenario;

fn error(text: &str) -> String {
    match Scenario::from_toml_str(text, "bad.toml", &[]) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

fn has(text: &str, parts: &[&str]) {
    let e = error(text);
    for p in parts {
        assert!(e.contains(p), "`{p}` missing from: {e}");
    }
}

#[test]
fn spatial_keys_need_the_spatial_model() {
    has("[plant]\ntrack_width = 0.2\n", &["bad.toml:2", "plant.track_width", "model = \"spatial\""]);
    has("[initial]\npsi = 1.0\n", &["bad.toml:2", "initial.psi", "model = \"spatial\""]);
    has("[path]\nkind = \"line\"\n", &["path", "model = \"spatial\""]);
    has("[controller.heading]\nkind = \"pd\"\n", &["controller.heading", "model = \"spatial\""]);
    has(
        "[plant]\nmodel = \"3d\"\n",
        &["bad.toml:2", "plant.model", "unknown value `3d`", "planar", "spatial"],
    );
}

#[test]
fn spatial_values_are_range_checked() {
    has(
        "[plant]\nmodel = \"spatial\"\ntrack_width = -0.1\n",
        &["bad.toml:3", "plant.track_width", "greater than 0"],
    );
    has(
        "[plant]\nmodel = \"spatial\"\n[controller.heading]\nkind = \"pd\"\nomega_n = 0\n",
        &["bad.toml:5", "controller.heading.omega_n"],
    );
    has(
        "[plant]\nmodel = \"spatial\"\n[controller.heading]\nkind = \"lqr\"\nlambda = 3\n",
        &["controller.heading.lambda", "not a key of heading kind `lqr`", "q_psi"],
    );
    has(
        "[plant]\nmodel = \"spatial\"\n[controller.heading]\nkind = \"steer\"\n",
        &["controller.heading.kind", "pd", "lqr", "adaptive_robust"],
    );
    has(
        "[plant]\nmodel = \"spatial\"\n[controller.heading]\nrho0 = 0.5\nrho_max = 0.1\n",
        &["controller.heading.rho_max", "rho0"],
    );
}

#[test]
fn paths_and_headings_are_checked() {
    let spatial = "[plant]\nmodel = \"spatial\"\n";
    has(&format!("{spatial}[path]\nspeed = 1.0\n"), &["path.kind", "is required", "figure_eight"]);
    has(
        &format!("{spatial}[path]\nkind = \"circle\"\nlength = 3.0\n"),
        &["path.length", "not a key of path kind `circle`"],
    );
    has(&format!("{spatial}[path]\nkind = \"circle\"\nradius = 0\n"), &["path.radius"]);
    has(&format!("{spatial}[path]\nkind = \"waypoints\"\n"), &["path.points", "is required"]);
    has(
        &format!("{spatial}[path]\nkind = \"waypoints\"\npoints = [[0, 0]]\n"),
        &["path.points", "point_count"],
    );
    has(&format!("{spatial}[path]\nkind = \"waypoints\"\npoints = [[0, 0], [0, 0]]\n"), &["path.points"]);
    has(
        &format!("{spatial}[path]\nkind = \"file\"\nfile = \"/nonexistent/p.csv\"\n"),
        &["path.file", "cannot read"],
    );
    has(
        &format!("{spatial}[path]\nkind = \"line\"\n[heading]\nkind = \"spin\"\n"),
        &["heading", "give [heading] or [path], not both"],
    );
    has(&format!("{spatial}[heading]\nkind = \"turn\"\nrate = 1.0\n"), &["heading.rate", "\"spin\" only"]);
    has(&format!("{spatial}[heading]\nkind = \"spin\"\nramp = 0\n"), &["heading.ramp"]);
}

#[test]
fn a_path_file_is_read_and_its_errors_name_the_line() {
    let dir = std::env::temp_dir().join(format!("twip-path-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("good.csv");
    std::fs::write(&good, "Y,X,label\n0,0,a\n0,2,b\n1,2,c\n").unwrap();
    let text =
        format!("[plant]\nmodel = \"spatial\"\n[path]\nkind = \"file\"\nfile = \"{}\"\n", good.display());
    let sc = Scenario::from_toml_str(&text, "p.toml", &[]).unwrap();
    let shape = &sc.spatial.unwrap().path.unwrap().shape;
    assert_eq!(*shape, twip_sim::spatial::PathShape::Points(vec![[0.0, 0.0], [2.0, 0.0], [2.0, 1.0]]));
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "X,Y\n0,0\n1,oops\n").unwrap();
    let text =
        format!("[plant]\nmodel = \"spatial\"\n[path]\nkind = \"file\"\nfile = \"{}\"\n", bad.display());
    has(&text, &["path.file", "line 3", "Y = `oops`"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn open_loop_wheel_torques() {
    has(
        "[controller]\nkind = \"open_loop\"\ntorque_left = { kind = \"constant\", value = 1 }\n",
        &["controller.torque_left", "spatial"],
    );
    has(
        "[plant]\nmodel = \"spatial\"\n[controller]\nkind = \"open_loop\"\ntorque = { kind = \"constant\", value = 1 }\ntorque_right = { kind = \"constant\", value = 1 }\n",
        &["controller.torque", "not both"],
    );
    // Open loop has no heading controller.
    has(
        "[plant]\nmodel = \"spatial\"\n[controller]\nkind = \"open_loop\"\n[controller.heading]\nkind = \"pd\"\n",
        &["controller.heading", "open-loop"],
    );
}
