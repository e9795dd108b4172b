//! Helpers shared by the end-to-end tests of the `tendon` binary (one module per subcommand).

use assert_cmd::Command;
use std::path::PathBuf;
use std::process::Output;

/// The built `tendon` binary of this package.
pub fn tendon() -> Command {
    assert_cmd::cargo::cargo_bin_cmd!("tendon")
}

/// Runs `tendon args...` with `stdin` (empty when `None`).
pub fn run(args: &[&str], stdin: Option<&str>) -> Output {
    let mut cmd = tendon();
    cmd.args(args);
    cmd.write_stdin(stdin.unwrap_or(""));
    cmd.output().expect("runs the binary")
}

/// Runs `tendon args...`, asserts exit 0 and parses stdout as JSON.
pub fn json(args: &[&str], stdin: Option<&str>) -> serde_json::Value {
    let out = succeeded(args, stdin);
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "tendon {args:?}: stdout is not JSON ({e}): {}",
            String::from_utf8_lossy(&out.stdout)
        )
    })
}

/// Runs `tendon args...`, asserts exit 0 and returns stdout as text.
pub fn text(args: &[&str], stdin: Option<&str>) -> String {
    String::from_utf8(succeeded(args, stdin).stdout).expect("UTF-8 output")
}

/// Runs `tendon args...` and asserts exit 0 (the message names the arguments and shows stderr).
pub fn succeeded(args: &[&str], stdin: Option<&str>) -> Output {
    let out = run(args, stdin);
    assert_eq!(
        out.status.code(),
        Some(0),
        "tendon {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// Asserts that `tendon args...` is refused as bad input: exit 2, nothing on stdout and exactly
/// one line on stderr, `tendon: ...`; returns that line.
pub fn refusal(args: &[&str], stdin: Option<&str>) -> String {
    one_line_failure(args, stdin, 2)
}

/// Asserts that `tendon args...`, a valid request, ends without an answer: exit 1, nothing on
/// stdout and exactly one line on stderr, `tendon: ...`; returns that line.
pub fn unanswered(args: &[&str], stdin: Option<&str>) -> String {
    one_line_failure(args, stdin, 1)
}

fn one_line_failure(args: &[&str], stdin: Option<&str>, code: i32) -> String {
    let out = run(args, stdin);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(code), "tendon {args:?}: {err}");
    assert_eq!(err.lines().count(), 1, "tendon {args:?}: {err}");
    assert!(err.starts_with("tendon: "), "tendon {args:?}: {err}");
    assert!(
        out.stdout.is_empty(),
        "tendon {args:?} printed {}",
        String::from_utf8_lossy(&out.stdout)
    );
    err
}

/// [`refusal`] whose line contains `needle`.
pub fn refused(args: &[&str], stdin: Option<&str>, needle: &str) {
    let err = refusal(args, stdin);
    assert!(
        err.contains(needle),
        "tendon {args:?}: {err:?} lacks {needle:?}"
    );
}

/// Path of a bundled example (`examples/NAME`) as a string argument.
pub fn example(name: &str) -> String {
    format!("{}/../../examples/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// A fresh, empty scratch directory `NAME` under cargo's per-target temporary directory.
pub fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("creates the scratch directory");
    dir
}

/// `v` (a JSON array of numbers) as a vector.
pub fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("{v} is not an array"))
        .iter()
        .map(|x| x.as_f64().unwrap_or_else(|| panic!("{x} is not a number")))
        .collect()
}

/// Every file of a synthesis report in `dir` but the measured `timing.json`, by name (sorted),
/// with its bytes.
pub fn report_files(dir: &std::path::Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.file_name().unwrap() != "timing.json")
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read(&p).unwrap())
        })
        .collect();
    v.sort();
    v
}
