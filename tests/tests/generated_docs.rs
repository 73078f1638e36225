//! `docs/generated/*.rs` hold the expansions of example games, pretty
//! printed; this test fails when they drift from what `game!` emits.
//! Regenerate after an intended change with
//!
//! ```text
//! GNE_BLESS=1 cargo test -p gne-tests --test generated_docs
//! ```

use std::path::PathBuf;

/// `(game source, relative to the workspace, generated file in docs/generated)`:
/// the games the paper runs, as gne-examples defines them.
const GAMES: [(&str, &str); 2] = [
    ("gne-examples/src/games/three_cars.rs", "three_cars.rs"),
    ("gne-examples/src/racing/game.rs", "racing.rs"),
];

/// The `game! { .. }` invocation of a source file.
fn game_macro(source: &str) -> syn::Macro {
    let file = syn::parse_file(source).expect("the game source parses");
    for item in file.items {
        if let syn::Item::Macro(m) = item
            && m.mac.path.is_ident("game")
        {
            return m.mac;
        }
    }
    panic!("no game! invocation found");
}

fn expansion(source_name: &str, source: &str) -> String {
    let expanded =
        gne_macros_codegen::try_expand(game_macro(source).tokens).expect("the game expands");
    let file: syn::File = syn::parse2(expanded).expect("the expansion is a valid file");
    let mut header = format!(
        "// The expansion of the `game!` invocation in `{source_name}`,\n\
         // pretty-printed. Generated; do not edit. A test checks that it matches\n\
         // what the macro emits; regenerate with\n\
         //     GNE_BLESS=1 cargo test -p gne-tests --test generated_docs\n\
         //\n\
         // The game as written:\n//\n"
    );
    let start = source.find("game! {").expect("invocation");
    for line in source[start..].lines() {
        header.push_str(format!("// {line}").trim_end());
        header.push('\n');
        if line == "}" {
            break;
        }
    }
    header.push('\n');
    header + &prettyplease::unparse(&file)
}

#[test]
fn generated_docs_match_the_macro() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let bless = std::env::var("GNE_BLESS").is_ok_and(|v| v == "1");
    let mut stale = Vec::new();
    for (source_name, doc_name) in GAMES {
        let source = std::fs::read_to_string(root.join(source_name)).expect("game source");
        let want = expansion(source_name, &source);
        let path = root.join("docs/generated").join(doc_name);
        if bless {
            std::fs::create_dir_all(path.parent().expect("parent")).expect("docs/generated");
            std::fs::write(&path, &want).expect("write the expansion");
            continue;
        }
        let have = std::fs::read_to_string(&path).unwrap_or_default();
        if have != want {
            let line = have
                .lines()
                .zip(want.lines())
                .position(|(a, b)| a != b)
                .map_or_else(
                    || have.lines().count().min(want.lines().count()) + 1,
                    |n| n + 1,
                );
            stale.push(format!(
                "docs/generated/{doc_name} (first difference at line {line})"
            ));
        }
    }
    assert!(
        stale.is_empty(),
        "the generated docs drifted from what game! emits: {}; regenerate with \
         `GNE_BLESS=1 cargo test -p gne-tests --test generated_docs` and review the diff",
        stale.join(", ")
    );
}
