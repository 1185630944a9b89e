//! Every WGSL file in `shaders/` parses and validates with naga, so a
//! broken shader fails a plain `cargo test` without any GPU. Pass files
//! are validated as the renderer builds them: with `common.wgsl` first.

#[test]
fn every_shader_parses_and_validates() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shaders");
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "wgsl") {
            continue;
        }
        let own = std::fs::read_to_string(&path).unwrap();
        let common = std::fs::read_to_string(dir.join("common.wgsl")).unwrap();
        // Passes that say they stand alone are validated alone.
        let standalone =
            path.file_name().is_some_and(|n| n == "common.wgsl") || own.contains("Standalone");
        let text = if standalone {
            own
        } else {
            format!("{common}\n{own}")
        };
        let module = naga::front::wgsl::parse_str(&text)
            .unwrap_or_else(|e| panic!("{}: {}", path.display(), e.emit_to_string(&text)));
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::all(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("{}: {e:?}", path.display()));
        count += 1;
    }
    assert!(count >= 1, "no shaders found in {}", dir.display());
}
