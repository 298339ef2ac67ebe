//! Every generated file is exactly what its generator in `codegen/` produces now.
//! (After changing a generator, run `cargo run -p shkernel-codegen`.)

#[test]
fn generated_files_are_up_to_date() {
    let root = env!("CARGO_MANIFEST_DIR");
    for (path, expected) in shkernel_codegen::outputs() {
        let actual = std::fs::read_to_string(format!("{root}/{path}"))
            .unwrap_or_else(|e| panic!("{path}: {e}"));
        assert!(
            actual == expected,
            "{path} differs from its generator's output: run `cargo run -p shkernel-codegen`"
        );
    }
}
