//! The `gne` command: JSON output of the small games against their known
//! answers, and clean failures on bad input.

use std::process::Command;

fn gne(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_gne"))
        .args(args)
        .output()
        .expect("gne runs")
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = gne(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

#[test]
fn three_cars_json_matches_the_closed_form() {
    for alpha in [0.01, 1.0, 100.0] {
        let v = json(&["three-cars", "--alpha", &alpha.to_string(), "--json"]);
        assert_eq!(v["status"], "solved");
        assert_eq!(v["certified"], true);
        let c = 1.5 - 0.75 / (1.0 + alpha);
        let x: Vec<f64> = v["x"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert!(
            (x[0] - 1.0).abs() < 1e-8 && (x[1] - c).abs() < 1e-8 && (x[2] - c).abs() < 1e-8,
            "{x:?}"
        );
        assert!((v["sigma"].as_f64().unwrap() - 0.75 / (1.0 + alpha)).abs() < 1e-8);
    }
}

#[test]
fn harker_json_finds_each_solution_from_its_start() {
    let cases = [
        ("1", "0,0", [5.0, 9.0]),
        ("20", "10,5", [10.0, 5.0]),
        ("20", "0,15", [5.0, 9.0]),
    ];
    for (alpha, start, expect) in cases {
        let v = json(&["harker", "--alpha", alpha, "--start", start, "--json"]);
        assert_eq!(v["status"], "solved");
        assert_eq!(v["certified"], true);
        let x: Vec<f64> = v["x"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert!(
            (x[0] - expect[0]).abs() < 1e-6 && (x[1] - expect[1]).abs() < 1e-6,
            "{alpha} {start}: {x:?}"
        );
    }
}

#[test]
fn bad_input_fails_cleanly_with_a_message() {
    for args in [
        &["three-cars", "--alpha", "-1"][..],
        &["three-cars", "--alpha=-1"][..],
        &["harker", "--start", "1,x"][..],
        &["sweep", "--alpha-min", "5", "--alpha-max", "1"][..],
        &["study", "--scenario", "no-such-scenario", "--races", "1"][..],
        &["study", "--races", "1", "--race-seconds", "0.25"][..],
    ] {
        let out = gne(args);
        assert!(!out.status.success(), "{args:?} should fail");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert!(!stderr.trim().is_empty(), "{args:?}: no message");
    }
}

#[test]
fn scenarios_json_lists_the_scenario_files_and_study_runs_one_by_path() {
    let all = json(&["scenarios", "--json"]);
    let names: Vec<&str> = all
        .as_array()
        .expect("a list")
        .iter()
        .map(|s| s["name"].as_str().expect("a name"))
        .collect();
    assert_eq!(names, ["paper", "close", "long"]);
    // `close` written to a file and shortened: the study runs it by path.
    let mut close = all[1].clone();
    close["race_seconds"] = serde_json::json!(0.3);
    let path = std::env::temp_dir().join(format!("gne-cli-scenario-{}.json", std::process::id()));
    std::fs::write(&path, close.to_string()).unwrap();
    let out = std::env::temp_dir().join(format!("gne-cli-study-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let study = json(&[
        "study",
        "--scenario",
        path.to_str().unwrap(),
        "--races",
        "2",
        "--jobs",
        "1",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    std::fs::remove_file(&path).unwrap();
    // Judged again from the store: every race without a collision is
    // closer than 100 m, none is closer than the collision distance.
    let dir = out.to_str().unwrap();
    let wide = json(&["summarize", dir, "--near-miss-distance", "100", "--json"]);
    let tight = json(&["summarize", dir, "--near-miss-distance", "0.3", "--json"]);
    std::fs::remove_dir_all(&out).unwrap();
    for (w, t) in [0, 1].map(|k| (&wide["scenarios"][k], &tight["scenarios"][k])) {
        let races = w["races"].as_u64().unwrap();
        let collisions = w["collisions"].as_u64().unwrap();
        assert_eq!(w["near_misses"].as_u64(), Some(races - collisions));
        assert_eq!(t["near_misses"], 0);
        assert_eq!(w["wins"], t["wins"]);
    }
    assert_eq!(study["races"], 2);
    let a = &study["scenarios"][0];
    assert_eq!(a["races"], 2);
    // 3 periods, 2 cars, 2 races.
    assert_eq!(a["solves"], 12);
    assert!(a["near_misses"].is_u64() && a["min_distance_median"].is_f64());
}
