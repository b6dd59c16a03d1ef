//! `include/satisfice.h` is what cbindgen generates from `src/lib.rs` with `cbindgen.toml`:
//! the test fails when the committed header is stale. `SATISFICE_BLESS=1 cargo test -p
//! satisfice-capi --test integration header::` rewrites it.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use std::path::Path;

#[test]
fn the_committed_header_is_what_cbindgen_generates() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).unwrap();
    let bindings = cbindgen::Builder::new()
        .with_config(config)
        .with_src(dir.join("src/lib.rs"))
        .generate()
        .unwrap();
    let mut generated = Vec::new();
    bindings.write(&mut generated);
    let generated = String::from_utf8(generated).unwrap();
    let path = dir.join("include/satisfice.h");
    if std::env::var_os("SATISFICE_BLESS").is_some() {
        std::fs::write(&path, &generated).unwrap();
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "capi/include/satisfice.h is stale: run `SATISFICE_BLESS=1 cargo test -p satisfice-capi --test integration header::`"
    );
    for function in [
        "satisfice_catalog_open",
        "satisfice_machine_run",
        "satisfice_error_get",
    ] {
        assert!(generated.contains(function), "{function} missing");
    }
}
