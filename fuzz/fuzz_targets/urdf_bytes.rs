//! `urdf_bytes`: raw bytes → `Model::from_urdf_str`. The input is split at its first NUL
//! byte: before it the document, after it an optional `base\ntip` pair. A document that is
//! valid UTF-8 is loaded with the default `UrdfOptions` and, when the pair is there, once
//! more with that base and tip (and `strict` from the pair's length parity). Checks that
//! loading never panics, hangs or exhausts memory: every document, well-formed or not,
//! gives `Ok` (a model with a movable joint) or an `Err` that can be printed. (No
//! algorithm runs here: see `urdf_structured`.)
#![no_main]

use libfuzzer_sys::fuzz_target;
use limbkin_core::{parse::urdf::UrdfOptions, Model};

fuzz_target!(|data: &[u8]| {
    let (doc, names) = match data.iter().position(|&b| b == 0) {
        Some(i) => (&data[..i], Some(&data[i + 1..])),
        None => (data, None),
    };
    let Ok(xml) = std::str::from_utf8(doc) else {
        return;
    };
    load(xml, &UrdfOptions::default());
    if let Some(names) = names.and_then(|n| std::str::from_utf8(n).ok()) {
        let mut it = names.splitn(2, '\n');
        let options = UrdfOptions {
            base: it.next().filter(|s| !s.is_empty()).map(String::from),
            tip: it.next().filter(|s| !s.is_empty()).map(String::from),
            strict: names.len() % 2 == 1,
            ..UrdfOptions::default()
        };
        load(xml, &options);
    }
});

fn load(xml: &str, options: &UrdfOptions) {
    match Model::from_urdf_str(xml, options) {
        Ok(model) => assert!(model.dof() > 0, "a loaded model has a movable joint"),
        Err(e) => drop(e.to_string()),
    }
}
