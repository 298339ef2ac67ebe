//! `cargo run -p shkernel-codegen`: rewrite every generated file of the shkernel crate.

use std::path::Path;

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    for (path, text) in shkernel_codegen::outputs() {
        let p = root.join(path);
        let old = std::fs::read_to_string(&p).unwrap_or_default();
        if old == text {
            println!("unchanged {path}");
        } else {
            std::fs::create_dir_all(p.parent().expect("generated files live in a folder"))
                .expect("create folder");
            std::fs::write(&p, text).expect("write generated file");
            println!("wrote     {path}");
        }
    }
}
