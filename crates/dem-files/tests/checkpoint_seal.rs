//! A checkpoint's digest line: a sealed text verifies, and an edited or cut one is refused.

use dem_files::checkpoint::{seal, verify};

#[test]
fn a_sealed_text_verifies_and_any_edit_is_refused() {
    let text = seal("ShearFlow((options: (snapshot_every: 1, checkpoint_every: 2), checkpoint: ()))");
    verify(&text, "c.ron").unwrap();
    let edited = text.replace("snapshot_every: 1", "snapshot_every: 2");
    let error = verify(&edited, "c.ron").unwrap_err().to_string();
    assert!(error.contains("edited or damaged"), "{error}");
    let cut = &text[..text.len() / 2];
    let error = verify(cut, "c.ron").unwrap_err().to_string();
    assert!(error.contains("no digest line"), "{error}");
}
