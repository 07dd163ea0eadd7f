//! Fuzzing the scene and checkpoint readers with proptest: the shipped configs, the test shear flow and a
//! real checkpoint, mutated (hostile numbers in place of literals, bytes inserted, deleted or replaced,
//! files cut short; checkpoints resealed so the mutations reach the value checks behind the digest), are
//! read, validated and planned — every check before a first step. Each must give `Ok` or an error, never a
//! panic or an abort; and a refusal names the file. Run briefly in CI (a few hundred cases, a fixed seed);
//! `PROPTEST_CASES=100000 PROPTEST_RNG_SEED=$RANDOM cargo test -p dem-files parser_fuzz` fuzzes longer (it found
//! a panic (a rod of spheres without inertia), an overflow (a count of 2^64 - 1 rods) and a start-up of minutes
//! (rods placed 1e6 m apart: every clump a shape of its own, each searched), all fixed and in the corpus).

use dem_files::checkpoint::{CheckpointWriter, RunOptions, seal};
use dem_files::input::parse;
use dem_files::laws::{ShearStart, check_checkpoint, shear};
use dem_files::scene::DEFAULT_SCENE;
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use std::path::Path;
use std::sync::OnceLock;

/// Numbers a hostile user writes.
const HOSTILE: [&str; 16] = [
    "NaN",
    "inf",
    "-inf",
    "-1.0",
    "0.0",
    "-0.0",
    "1e300",
    "1e-300",
    "1.7976931348623157e308",
    "5e-324",
    "18446744073709551615",
    "4294967296",
    "0",
    "2.0",
    "0.5",
    "1e6",
];

/// The texts to mutate: every shipped config and the test shear flow.
fn scenes() -> Vec<String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut texts = vec![DEFAULT_SCENE.to_string()];
    for entry in std::fs::read_dir(root.join("../../configs")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "ron") && !path.to_string_lossy().contains("bench_") {
            texts.push(std::fs::read_to_string(path).unwrap());
        }
    }
    texts.push(std::fs::read_to_string(root.join("../../tests/data/tiny_shear.ron")).unwrap());
    texts.push(std::fs::read_to_string(root.join("../../tests/data/tiny_pour.ron")).unwrap());
    texts
}

/// A real checkpoint of the test shear flow (written once, by the engine itself).
fn checkpoint() -> &'static str {
    static TEXT: OnceLock<String> = OnceLock::new();
    TEXT.get_or_init(|| {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(root.join("../../tests/data/tiny_shear.ron")).unwrap();
        let dem_files::SceneFile::ShearFlow(scene) = parse(&text, "tiny_shear.ron").unwrap() else {
            panic!("the test shear flow is a shear flow")
        };
        let path = std::env::temp_dir().join(format!("dem-fuzz-{}.ron", std::process::id()));
        let writer = CheckpointWriter {
            path: path.clone(),
            options: RunOptions { snapshot_every: 0, checkpoint_every: 3, ..RunOptions::default() },
        };
        shear(ShearStart::Scene(&scene), &mut |_, _| {}, &writer).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        let _ = std::fs::remove_file(&path);
        text
    })
}

/// One mutation of a text.
#[derive(Clone, Debug)]
enum Mutation {
    /// The `k`-th number literal becomes a hostile one.
    Number(usize, usize),
    /// A byte inserted at a relative position.
    Insert(f64, u8),
    /// A run of bytes deleted at a relative position.
    Delete(f64, usize),
    /// Cut at a relative position.
    Cut(f64),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        4 => (any::<usize>(), 0..HOSTILE.len()).prop_map(|(k, h)| Mutation::Number(k, h)),
        2 => (0.0..1.0f64, prop::sample::select(b"()[],:.-+eE0123456789\"\\ \nSomeNone_x\xef\xbb\xbf".to_vec()))
            .prop_map(|(at, b)| Mutation::Insert(at, b)),
        2 => (0.0..1.0f64, 1usize..8).prop_map(|(at, n)| Mutation::Delete(at, n)),
        1 => (0.0..1.0f64).prop_map(Mutation::Cut),
    ]
}

/// The byte offset at relative position `at` of `text`, moved back to a character boundary.
fn boundary(text: &str, at: f64) -> usize {
    let mut i = ((text.len() as f64) * at) as usize;
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

fn apply(text: &str, m: &Mutation) -> String {
    match *m {
        Mutation::Number(k, h) => {
            let spans: Vec<(usize, usize)> = number_spans(text);
            if spans.is_empty() {
                return text.to_string();
            }
            let (a, b) = spans[k % spans.len()];
            format!("{}{}{}", &text[..a], HOSTILE[h], &text[b..])
        }
        Mutation::Insert(at, byte) => {
            let i = boundary(text, at);
            let inserted = String::from_utf8_lossy(&[byte]).into_owned();
            format!("{}{inserted}{}", &text[..i], &text[i..])
        }
        Mutation::Delete(at, n) => {
            let i = boundary(text, at);
            let j = boundary(text, ((i + n).min(text.len()) as f64) / text.len().max(1) as f64);
            let j = j.max(i);
            format!("{}{}", &text[..i], &text[j..])
        }
        Mutation::Cut(at) => text[..boundary(text, at)].to_string(),
    }
}

/// Byte spans of the number literals of `text` (outside comments).
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let bytes = text.as_bytes();
    let mut spans = Vec::new();
    let mut i = 0;
    let mut in_comment = false;
    while i < bytes.len() {
        let c = bytes[i];
        if c == b'\n' {
            in_comment = false;
        } else if c == b'/' && bytes.get(i + 1) == Some(&b'/') {
            in_comment = true;
        }
        let starts = !in_comment
            && (c.is_ascii_digit() || (c == b'-' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit)))
            && (i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_'));
        if starts {
            let start = i;
            i += 1;
            while i < bytes.len() && (bytes[i].is_ascii_digit() || b".eE-+".contains(&bytes[i])) {
                i += 1;
            }
            spans.push((start, i));
        } else {
            i += 1;
        }
    }
    spans
}

proptest! {
    // A fixed seed in CI (a red run is reproducible); `PROPTEST_RNG_SEED` and `PROPTEST_CASES` explore more.
    #![proptest_config(ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(400),
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(std::env::var("PROPTEST_RNG_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(2026)),
        ..ProptestConfig::default()
    })]

    #[test]
    fn a_mutated_scene_is_read_validated_and_planned_without_a_panic(
        which in any::<usize>(),
        mutations in prop::collection::vec(mutation(), 1..4),
    ) {
        let bases = scenes();
        let mut text = bases[which % bases.len()].clone();
        for m in &mutations {
            text = apply(&text, m);
        }
        if let Ok(file) = parse(&text, "fuzzed.ron") {
            // 64 MiB: a mutation may ask for a large but possible scene; the fuzz plans only small ones.
            match dem_files::plan::plan_within(&file, &text, "fuzzed.ron", 64.0 * 1024.0 * 1024.0) {
                Ok(plan) => prop_assert!(plan.total().seconds.is_finite()),
                Err(e) => prop_assert!(e.to_string().contains("fuzzed.ron"), "{e:#}"),
            }
        }
    }

    #[test]
    fn a_mutated_checkpoint_is_refused_or_checked_without_a_panic(
        mutations in prop::collection::vec(mutation(), 1..3),
        reseal in any::<bool>(),
    ) {
        let original = checkpoint();
        let body = original.rsplit_once("\n// digest:").map_or(original, |(body, _)| body);
        let mut text = body.to_string();
        for m in &mutations {
            text = apply(&text, m);
        }
        let text = if reseal { seal(&text) } else { format!("{text}{}", &original[body.len()..]) };
        if let Err(e) = check_checkpoint(&text, "fuzzed.ron") {
            let message = dem_output::message(&e);
            prop_assert!(message.contains("fuzzed.ron"), "{message}");
        }
    }
}

#[test]
fn the_checkpoint_to_fuzz_is_itself_valid() {
    check_checkpoint(checkpoint(), "checkpoint.ron").unwrap();
}
