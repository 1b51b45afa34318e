//! Running the `bspaint` binary: in a scratch directory of its own, with what it printed.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs `bspaint` with `args` in `dir`.
pub fn bspaint(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bspaint"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run bspaint")
}

/// Runs `bspaint` with `args` in `dir` and asserts that it succeeded.
pub fn run_ok(args: &[&str], dir: &Path) -> Output {
    let o = bspaint(args, dir);
    assert!(o.status.success(), "bspaint {args:?}: {}", stderr(&o));
    o
}

/// A fresh directory for one test, under the target directory: `group` keeps the test
/// binaries (which run at the same time) apart.
pub fn scratch(group: &str, name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(group)
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a scratch directory");
    dir
}

/// What the run printed on stdout.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// What the run printed on stderr.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The `key=value` pairs of the last line printed.
pub fn summary(o: &Output) -> HashMap<String, String> {
    let text = stdout(o);
    let last = text.lines().last().unwrap_or_default().to_owned();
    last.split_whitespace()
        .filter_map(|kv| kv.split_once('='))
        .map(|(k, v)| (k.to_owned(), v.to_owned()))
        .collect()
}

/// Asserts that the run failed cleanly (exit status 1, no panic) and said each of
/// `needles` on stderr.
pub fn assert_clean_failure(o: &Output, needles: &[&str]) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    for n in needles {
        assert!(err.contains(n), "{err:?} lacks {n:?}");
    }
}
