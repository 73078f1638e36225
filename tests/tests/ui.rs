//! Compile-fail cases of `game!`: one per diagnostic, each with the exact
//! message and span rustc prints (`tests/ui/*.stderr`, relative to the workspace). Regenerate the
//! expected output after an intended change with `TRYBUILD=overwrite`.

#[test]
fn diagnostics() {
    let t = trybuild::TestCases::new();
    t.compile_fail("ui/*.rs");
}
