//! No single-token change to the teaching-building scene makes `Scene::parse` or the world's
//! checks (`World::checked`) panic: every mutant either loads or is refused with an error.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::panic::{catch_unwind, AssertUnwindSafe};
use wivi_sim::{Scene, SceneError, World};

/// How many mutants one run tries.
const MUTANTS: usize = 1000;

/// Splits TOML text into tokens: strings, comments, bare words (numbers, keys), punctuation,
/// whitespace. Joining the tokens gives the text back.
fn tokens(text: &str) -> Vec<String> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let start = i;
        if c == '"' {
            i += 1;
            while i < chars.len() && chars[i] != '"' && chars[i] != '\n' {
                i += if chars[i] == '\\' { 2 } else { 1 };
            }
            i = (i + 1).min(chars.len());
        } else if c == '#' {
            while i < chars.len() && chars[i] != '\n' {
                i += 1;
            }
        } else if c.is_alphanumeric() || "+-._:".contains(c) {
            while i < chars.len() && (chars[i].is_alphanumeric() || "+-._:".contains(chars[i])) {
                i += 1;
            }
        } else {
            i += 1;
        }
        out.push(chars[start..i].iter().collect());
    }
    out
}

/// Replacement values that probe ranges, types and parsing.
const NUMBERS: &[&str] = &[
    "0",
    "-1",
    "-0.0",
    "1e30",
    "-1e30",
    "1e-30",
    "nan",
    "inf",
    "-inf",
    "4294967295",
    "99999999999999999999",
    "0.001",
    "3.5",
    "1000",
    "-1000.5",
    "\"7\"",
    "true",
    "[]",
    "{}",
];
const WORDS: &[&str] = &[
    "\"\"",
    "\"nowhere\"",
    "\"#zzzzzz\"",
    "\"closed\"",
    "\"open\"",
    "\"box\"",
    "\"cylinder\"",
    "\"2.4GHz\"",
    "\"Corridor A\"",
    "\"concrete\"",
    "\"aa:bb:cc:dd:ee:ff\"",
    "x",
    "=",
    "[",
    "]",
    "{",
    "}",
    ",",
    "\n",
    "[[walls]]",
    "[[furniture]]",
    "[survey]",
];

fn mutate(toks: &[String], rng: &mut ChaCha8Rng) -> String {
    let meaningful: Vec<usize> = (0..toks.len())
        .filter(|&i| !toks[i].trim().is_empty() && !toks[i].starts_with('#'))
        .collect();
    let numbers: Vec<usize> = meaningful
        .iter()
        .copied()
        .filter(|&i| toks[i].parse::<f64>().is_ok())
        .collect();
    let mut out: Vec<String> = toks.to_vec();
    // Half the mutants change a number: they mostly parse and test the validation.
    if rng.random_bool(0.5) {
        let i = numbers[rng.random_range(0..numbers.len())];
        out[i] = NUMBERS[rng.random_range(0..NUMBERS.len())].to_string();
        return out.concat();
    }
    let i = meaningful[rng.random_range(0..meaningful.len())];
    match rng.random_range(0..5) {
        0 => out[i] = WORDS[rng.random_range(0..WORDS.len())].to_string(),
        2 => out[i].clear(),
        3 => out[i] = format!("{} {}", toks[i], toks[i]),
        4 => {
            let j = meaningful[rng.random_range(0..meaningful.len())];
            out[i] = toks[j].clone();
        }
        _ => {
            let j = meaningful[rng.random_range(0..meaningful.len())];
            out.swap(i, j);
        }
    }
    out.concat()
}

#[test]
fn no_single_token_mutation_of_the_teaching_building_makes_the_loader_panic() {
    let path = wivi_test_support::building_toml();
    let text = std::fs::read_to_string(&path).unwrap();
    let toks = tokens(&text);
    assert_eq!(toks.concat(), text, "the tokenizer must give the text back");
    let load = |text: &str| -> Result<World, SceneError> {
        Scene::parse(text, &path).and_then(|scene| World::checked(&scene, &path))
    };
    assert!(load(&text).is_ok());

    // The default hook would print every caught panic; count them instead.
    std::panic::set_hook(Box::new(|_| {}));
    let mut rng = ChaCha8Rng::seed_from_u64(0x5ce1e);
    let (mut loaded, mut refused, mut panicked) = (0, 0, Vec::new());
    for n in 0..MUTANTS {
        let mutant = mutate(&toks, &mut rng);
        match catch_unwind(AssertUnwindSafe(|| load(&mutant))) {
            Ok(Ok(_)) => loaded += 1,
            Ok(Err(e)) => {
                refused += 1;
                assert!(!e.to_string().contains('\n'), "mutant {n}: {e}");
            }
            Err(_) => panicked.push(n),
        }
    }
    let _ = std::panic::take_hook();
    eprintln!(
        "{MUTANTS} mutants: {loaded} loaded, {refused} refused, {} panicked",
        panicked.len()
    );
    assert!(panicked.is_empty(), "mutants {panicked:?} panicked");
    // The mutations must exercise both outcomes, or the test proves nothing. (The layout
    // rules refuse most mutants that move a piece, an opening or a poster: about one in ten
    // still loads.)
    assert!(
        refused > MUTANTS / 4 && loaded > MUTANTS / 20,
        "loaded {loaded}, refused {refused}"
    );
}
