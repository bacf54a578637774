//! `eyrie bench` as a user runs it: the three formats, the selections, determinism across two
//! invocations, quiet output when piped, and errors.

use std::process::{Command, Output};

fn bench(args: &[&str]) -> Output {
    let output = Command::new(env!("CARGO_BIN_EXE_eyrie")).arg("bench").args(args).output().unwrap();
    assert!(output.status.success() || !args.is_empty(), "{output:?}");
    output
}

fn stdout(args: &[&str]) -> String {
    let out = bench(args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stderr.is_empty(), "no progress bar when piped: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

const SMALL: [&str; 6] = ["--runs", "2", "--scenarios", "paper/one", "--iterations", "60"];

fn json_rows(extra: &[&str]) -> Vec<serde_json::Value> {
    let args: Vec<&str> = SMALL.iter().chain(extra).chain(&["--format", "json"]).copied().collect();
    let doc: serde_json::Value = serde_json::from_str(&stdout(&args)).unwrap();
    let keys: Vec<&String> = doc.as_object().unwrap().keys().collect();
    assert_eq!(keys, ["rows"]);
    doc["rows"].as_array().unwrap().clone()
}

#[test]
fn json_rows_have_exactly_the_table_keys_and_repeat_across_invocations() {
    let rows = json_rows(&[]);
    assert_eq!(rows.len(), 6);
    let algorithms: Vec<&str> = rows.iter().map(|r| r["algorithm"].as_str().unwrap()).collect();
    assert_eq!(algorithms, ["igeo", "geo", "de", "ga", "sa", "pso"]);
    let mut keys: Vec<&str> = rows[0].as_object().unwrap().keys().map(String::as_str).collect();
    keys.sort_unstable();
    let mut want = ["scenario", "algorithm", "runs", "best", "worst", "mean", "mean_length", "success_rate", "mean_ms"];
    want.sort_unstable();
    assert_eq!(keys, want);
    for r in &rows {
        assert_eq!(r["scenario"], "paper/one");
        assert_eq!(r["runs"], 2);
        assert!(r["best"].as_f64().unwrap() <= r["worst"].as_f64().unwrap());
    }
    let untimed = |mut rows: Vec<serde_json::Value>| {
        rows.iter_mut().for_each(|r| r["mean_ms"] = serde_json::Value::Null);
        rows
    };
    assert_eq!(untimed(rows), untimed(json_rows(&[])));
}

#[test]
fn algorithms_select_rows_and_csv_has_a_header() {
    let args: Vec<&str> = SMALL.iter().chain(&["--algorithms", "igeo,geo", "--format", "csv"]).copied().collect();
    let csv = stdout(&args);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "scenario,algorithm,runs,best,worst,mean,mean_length,success_rate,mean_ms");
    assert_eq!(lines.len(), 3);
    assert!(lines[1].starts_with("paper/one,igeo,2,") && lines[2].starts_with("paper/one,geo,2,"));
    assert!(lines[1..].iter().all(|l| l.split(',').count() == 9));
}

#[test]
fn markdown_is_the_default() {
    let args: Vec<&str> = SMALL.iter().chain(&["--algorithms", "de"]).copied().collect();
    let md = stdout(&args);
    let lines: Vec<&str> = md.lines().collect();
    assert_eq!(lines.len(), 3);
    assert!(lines[0].starts_with("| scenario | algorithm | runs | best | worst | mean |"));
    assert!(lines[2].starts_with("| paper/one | DE | 2 | "));
}

#[test]
fn bad_arguments_fail_with_a_message() {
    let out = bench(&["--algorithms", "cmaes"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown algorithm `cmaes`"));
    let out = bench(&["--runs", "0"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("runs"));
    let out = bench(&["--scenarios", "paper/nine", "--runs", "1"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("scenarios[0]"));
}
