//! A URDF file through the whole pipeline: the declaration that names it (its first and last
//! links as base and tip), the derivation and the emission, and the URDF and MJCF written
//! back. Any input must expand or give a `DeclError`, never a panic, a stack overflow, a hang
//! or memory blow-up.
#![no_main]
#![forbid(unsafe_code)]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(urdf) = std::str::from_utf8(data) else {
        return;
    };
    let links = link_names(urdf);
    let (Some(base), Some(tip)) = (links.first(), links.last()) else {
        return;
    };
    let src = format!("chain Fuzzed {{ urdf: \"robot.urdf\", base: \"{base}\", tip: \"{tip}\"; }}");
    let load = |_: &str| Ok(urdf.to_string());
    // a smaller budget than the library's, within the fuzzer's per-input timeout
    let _ = codegen::cas::limits::with_work_limit(50_000, || {
        let _ = codegen::expand_declaration_with(&src, &load);
        if let Ok(decl) = codegen::model::parse_declaration_with(&src, &load) {
            for chain in &decl.chains {
                let _ = codegen::description::urdf::chain_urdf(chain);
                let _ = codegen::description::mjcf::chain_mjcf(chain, 100.0, 1e3);
            }
        }
        Ok::<(), codegen::cas::CasError>(())
    });
});

/// The names in `<link name="...">`, in order (no quote or backslash in them, so that they
/// fit in the declaration's string).
fn link_names(urdf: &str) -> Vec<&str> {
    urdf.split("<link")
        .skip(1)
        .filter_map(|rest| {
            let start = rest.find("name=\"")? + 6;
            let name = &rest[start..start + rest[start..].find('"')?];
            (!name.contains(['\\', '"'])).then_some(name)
        })
        .collect()
}
