//! Prints the expansion of a `game!` body read from a file (for debugging):
//! `cargo run -p gne-macros-codegen --example expand -- path/to/game.rs`.
//! The file holds a `game! { .. }` invocation; the expansion is printed
//! as formatted Rust (through rustfmt if it is installed).
fn main() {
    let path = std::env::args()
        .nth(1)
        .expect("usage: expand <file with a game! invocation>");
    let text = std::fs::read_to_string(&path).expect("readable file");
    let start = text.find("game! {").expect("a game! invocation");
    let body_start = start + "game! {".len();
    // The matching closing brace of the invocation.
    let mut depth = 1;
    let mut end = body_start;
    for (i, c) in text[body_start..].char_indices() {
        match c {
            '{' => depth += 1,
            '}' => {
                depth -= 1;
                if depth == 0 {
                    end = body_start + i;
                    break;
                }
            }
            _ => {}
        }
    }
    let tokens: proc_macro2::TokenStream = text[body_start..end].parse().expect("tokens");
    match gne_macros_codegen::try_expand(tokens) {
        Ok(code) => println!("{code}"),
        Err(e) => {
            for e in e {
                eprintln!("error: {e}");
            }
            std::process::exit(1);
        }
    }
}
