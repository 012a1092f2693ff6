//! tests/golden.c, compiled with the system's C compiler (`$CC`, default `cc`) against
//! include/elsync_follower.h and linked with this crate's staticlib, replays the golden steps.

use std::path::Path;
use std::process::Command;

#[test]
fn a_c_program_linked_with_the_staticlib_replays_the_golden_steps() {
    let exe = std::env::current_exe().unwrap();
    // `cargo test` leaves the staticlib beside the test in target/<profile>/deps.
    let deps = exe.parent().unwrap();
    let lib = deps.join(format!("lib{}.a", env!("CARGO_PKG_NAME").replace('-', "_")));
    assert!(lib.exists(), "{} was not built", lib.display());
    let program = Path::new(env!("CARGO_TARGET_TMPDIR")).join("golden_c");
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let compiled = Command::new(cc)
        .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-O1"])
        .arg(dir.join("tests/golden.c"))
        .arg(&lib)
        .args(["-lm", "-lpthread", "-ldl", "-o"])
        .arg(&program)
        .status()
        .unwrap();
    assert!(compiled.success(), "the C program did not compile");
    let run = Command::new(&program).output().unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
}
