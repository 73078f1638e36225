//! The expansion on token streams: the documented f64/dual rewriting (which
//! values alone cannot show: `2.0 * x` and `x * 2.0` evaluate the same, but
//! only one keeps `D op f64`), and the error count of games with several
//! mistakes (every error reported, none caused by another).

use quote::quote;

/// The element bodies (`[ ... ]` returned by `eval`) of a one-player game
/// with these cost terms, as token strings.
fn cost_bodies(terms: proc_macro2::TokenStream) -> String {
    let code = gne_macros_codegen::try_expand(quote! {
        struct G {
            params { a: f64, dt: f64, n: usize }
            player p { var x; var v; minimize { #terms } }
        }
    })
    .expect("expands");
    code.to_string()
}

#[test]
fn constants_are_lifted_or_moved_right() {
    let code = cost_bodies(quote! {
        2.0 * x;
        dt + x;
        1.0 - x;
        a / x;
        v * v / 2;
        a / 2.0 * v;
        x * dt - 1.0;
        (n as f64) * x;
    });
    for want in [
        "[__gne_s0 * 2.0]",
        "[__gne_s0 + __gne_game . dt]",
        "[D :: from (1.0) - __gne_s0]",
        "[D :: from (__gne_game . a) / __gne_s0]",
        "[__gne_s0 * __gne_s0 / 2.0]",
        "[__gne_s0 * (__gne_game . a / 2.0)]",
        "[__gne_s0 * __gne_game . dt - 1.0]",
        "[__gne_s0 * (__gne_game . n as f64)]",
    ] {
        assert!(code.contains(want), "missing `{want}` in\n{code}");
    }
}

fn error_count(game: proc_macro2::TokenStream) -> Vec<String> {
    match gne_macros_codegen::try_expand(game) {
        Ok(_) => Vec::new(),
        Err(e) => e.into_iter().map(|e| e.to_string()).collect(),
    }
}

#[test]
fn every_error_is_reported_once() {
    let errors = error_count(quote! {
        struct G {
            params { dt: f64, dt: f64 }
            player car1 {
                var x; var v: [2];
                minimize -x + car2.y + v; // one error: the unknown variable (the statement stops there)
                subject_to { x == car2.x; v[2] <= 1.0; u <= 1.0; }
            }
            player car2 { var x; }
            shared { car1.x <= cra3.x; x <= 1.0; }
        }
    });
    let expected = [
        "duplicate parameter `dt`",
        "player `car2` has no variable `y`",
        "a decision variable of another player",
        "component index 2 out of range",
        "unknown name `u`",
        "player `car2` has no cost",
        "unknown player or parameter `cra3`",
        "`x` needs a player in `shared`: write `car1.x` or `car2.x`",
    ];
    assert_eq!(errors.len(), expected.len(), "{errors:#?}");
    for (e, want) in errors.iter().zip(expected) {
        assert!(e.contains(want), "`{e}` should say `{want}`");
    }
}

#[test]
fn a_valid_game_has_no_errors_and_a_broken_statement_only_its_own() {
    assert!(
        error_count(quote! {
            struct G { player p { var x; minimize x * x; subject_to { 0.0 <= x <= 1.0; } } }
        })
        .is_empty()
    );
    // A vector in arithmetic is one error, not also "no decision variable".
    let errors = error_count(quote! {
        struct G { player p { var v: [2]; minimize v + 1.0; } }
    });
    assert_eq!(errors.len(), 1, "{errors:#?}");
    assert!(errors[0].contains("is a vector of 2 components: arithmetic needs scalars"));
}
