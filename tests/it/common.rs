//! Running the vperf binary from integration tests.

use std::path::PathBuf;
use std::process::{Command, Output, Stdio};

/// Result of one run of the binary.
pub struct Run {
    pub status: i32,
    pub stdout: String,
    pub stderr: String,
}

pub fn vperf(args: &[&str]) -> Run {
    let out: Output = Command::new(env!("CARGO_BIN_EXE_vperf"))
        .args(args)
        .stdin(Stdio::null())
        .output()
        .expect("run vperf");
    Run {
        status: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// Runs vperf with `input` on standard input.
pub fn vperf_with_stdin(args: &[&str], input: &[u8]) -> Run {
    use std::io::Write;
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_vperf"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // vperf may stop reading at its limit and exit: a broken pipe here is fine.
    let _ = child.stdin.take().unwrap().write_all(input);
    let out = child.wait_with_output().unwrap();
    Run {
        status: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// A fresh scratch folder for one test.
pub fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("vperf-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// CSV text as rows of cells (no quoting in vperf's numeric output).
pub fn csv_rows(text: &str) -> Vec<Vec<String>> {
    text.lines()
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

/// The column `name` of a CSV as numbers (`None` for empty cells).
pub fn column(text: &str, name: &str) -> Vec<Option<f64>> {
    let rows = csv_rows(text);
    let i = rows[0]
        .iter()
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("no column {name} in {:?}", rows[0]));
    rows[1..].iter().map(|r| r[i].parse().ok()).collect()
}

/// A run that must succeed.
pub fn ok(args: &[&str]) -> Run {
    let r = vperf(args);
    assert_eq!(r.status, 0, "vperf {args:?}: {}", r.stderr);
    r
}

/// The JSON document of a run that must succeed (`--json` is added).
pub fn json(args: &[&str]) -> serde_json::Value {
    let mut a = args.to_vec();
    a.push("--json");
    serde_json::from_str(&ok(&a).stdout).unwrap()
}

/// The column `name` of a CSV as numbers, every cell filled.
pub fn nums(text: &str, name: &str) -> Vec<f64> {
    column(text, name)
        .into_iter()
        .map(|x| x.unwrap_or_else(|| panic!("empty cell in {name}")))
        .collect()
}
