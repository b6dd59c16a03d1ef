//! The one-pass TOML cue-data reader against the general TOML parser: whatever the reader
//! reads, the parser reads to the same manifest, bit for bit (a name given twice aside: the
//! reader leaves that to the loader, and the parser must refuse it).
#![no_main]

use libfuzzer_sys::fuzz_target;
use satisfice_compiler::manifest::DataManifest;
use satisfice_compiler::syntax::data_reader::read_toml;

/// The manifest with every number's bits.
fn exact(m: &DataManifest) -> Vec<String> {
    let mut out = vec![format!("{} {:?}", m.decision, m.alternatives)];
    for c in &m.cues {
        out.push(format!("{} {:?}", c.id, c.uniform));
        for (name, v) in c.values.iter().flat_map(|v| v.iter()) {
            out.push(format!("{name:?}={:x}", v.to_bits()));
        }
    }
    out
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Some(fast) = read_toml(text) else {
        return;
    };
    let repeats = fast
        .cues
        .iter()
        .filter_map(|c| c.values.as_ref())
        .any(|v| v.repeats_a_name());
    match toml::from_str::<DataManifest>(text) {
        Ok(general) => {
            assert!(!repeats, "the parser took a repeated name");
            assert_eq!(exact(&fast), exact(&general), "read differently");
        }
        Err(e) => assert!(repeats, "the reader read what the parser refuses: {e}"),
    }
});
