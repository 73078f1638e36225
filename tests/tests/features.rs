//! The rest of the language on small games: layouts, bounds and elements
//! checked against what the statements say, and the runtime checks.

use gne_core::element::{DerivativeOrder, ElementOutput};
use gne_core::game::{ElementKind, Game, GameError};
use gne_tests::check::{Points, check_element_derivatives, local};
use gne_tests::features::{Coincide, Disjoint, Features, FeaturesKey};

fn features(n: usize) -> Features {
    Features {
        n,
        m: 1,
        lim: [2.0, 0.5, 1.5],
        target: 0.3,
        offset: 0,
    }
}

#[test]
fn layout_bounds_and_fixed_variables() {
    let n = 3;
    let game = features(n);
    let s = game.structure().unwrap();
    s.validate().unwrap();
    let (x, st, c) = (
        s.block("a", "x").unwrap(),
        s.block("a", "s").unwrap(),
        s.block("a", "c").unwrap(),
    );
    let y = s.block("b", "y").unwrap();
    assert_eq!((x.offset, x.dim, x.stages.clone()), (0, 3, 0..n + 1));
    assert_eq!(
        (st.offset, st.dim, st.stages.clone()),
        (3 * (n + 1), 1, 0..n)
    );
    assert_eq!(
        (c.offset, c.dim, c.stages.clone()),
        (3 * (n + 1) + n, 1, 0..1)
    );
    assert_eq!(y.offset, c.offset + 1);
    assert_eq!(s.num_vars(), y.offset + 1);
    // x[0] fixed by an array literal; later stages boxed by lim[j]; the
    // `x[offset + 1][1] <= 0.25` bound (offset = 0) tightens x[1][1].
    for j in 0..3 {
        let v = x.index(0, j).unwrap();
        assert_eq!(
            (s.lower[v], s.upper[v]),
            ([0.0, 0.5, 1.0][j], [0.0, 0.5, 1.0][j])
        );
        for k in 1..=n {
            let v = x.index(k, j).unwrap();
            let hi = if (k, j) == (1, 1) { 0.25 } else { game.lim[j] };
            assert_eq!((s.lower[v], s.upper[v]), (-game.lim[j], hi), "x[{k}][{j}]");
        }
    }
    // Staged scalar inputs: no bounds (their chained constraint is an element).
    for k in 0..n {
        let v = st.index(k, 0).unwrap();
        assert_eq!((s.lower[v], s.upper[v]), (f64::NEG_INFINITY, f64::INFINITY));
    }
    // `c == 2.0` fixes c; the shared `b.y <= 3.0` is a bound of b's variable.
    assert_eq!((s.lower[c.offset], s.upper[c.offset]), (2.0, 2.0));
    assert_eq!(
        (s.lower[y.offset], s.upper[y.offset]),
        (f64::NEG_INFINITY, 3.0)
    );
    // Elements: 3n + n + 1 cost terms of a, one of b, n equalities, n
    // two-sided inequalities, one shared.
    let kinds = |f: &dyn Fn(&ElementKind) -> bool| s.elements.iter().filter(|e| f(&e.kind)).count();
    assert_eq!(
        kinds(&|k| *k == ElementKind::Cost { player: 0 }),
        3 * n + n + 1
    );
    assert_eq!(kinds(&|k| *k == ElementKind::Cost { player: 1 }), 1);
    assert_eq!(kinds(&|k| *k == ElementKind::Equality { player: 0 }), n);
    assert_eq!(kinds(&|k| *k == ElementKind::Inequality { player: 0 }), n);
    assert_eq!(kinds(&|k| *k == ElementKind::Shared), 1);
    for e in &s.elements {
        match e.key {
            // A runtime component index gathers the whole stage vector.
            FeaturesKey::AMinimize0 { k, j } => {
                assert_eq!(
                    e.vars,
                    (0..3).map(|c| x.index(k, c).unwrap()).collect::<Vec<_>>()
                );
                assert_eq!(e.label, format!("a.minimize[0][k={k}, j={j}]"));
            }
            FeaturesKey::AMinimize1 { k } => assert_eq!(e.vars, [st.index(k, 0).unwrap()]),
            // Constant components of two stages: three variables.
            FeaturesKey::AMinimize2 => {
                assert_eq!(
                    e.vars,
                    [c.offset, x.index(1, 1).unwrap(), x.index(n, 2).unwrap()]
                );
            }
            // `x[k + 1][0]` enters linearly: it comes last.
            FeaturesKey::ASubjectTo0 { k } => {
                assert_eq!(
                    e.vars,
                    [
                        x.index(k, 0).unwrap(),
                        st.index(k, 0).unwrap(),
                        x.index(k + 1, 0).unwrap()
                    ]
                );
            }
            FeaturesKey::ASubjectTo3 { k } => {
                assert_eq!(
                    (e.vars.clone(), e.outputs),
                    (vec![st.index(k, 0).unwrap(), c.offset], 2)
                );
            }
            FeaturesKey::Shared1 => assert_eq!(e.vars, [c.offset, y.offset]),
            FeaturesKey::BMinimize0 => assert_eq!(e.vars, [y.offset, c.offset]),
        }
    }
}

#[test]
fn element_values_are_the_statements() {
    let game = features(2);
    let s = game.structure().unwrap();
    let mut pts = Points::new(99);
    let point = pts.vec(s.num_vars(), -1.0, 1.0);
    let mut out = ElementOutput::new(3, 2);
    for e in &s.elements {
        let v = local(&point, &e.vars);
        game.eval_element(&e.key, &v, DerivativeOrder::Value, &mut out)
            .unwrap();
        let want: Vec<f64> = match e.key {
            FeaturesKey::AMinimize0 { j, .. } => vec![(v[j] - game.target) * (v[j] - game.target)],
            FeaturesKey::AMinimize1 { .. } => vec![v[0] * v[0]],
            FeaturesKey::AMinimize2 => vec![v[0] * v[0] + v[1] * v[2]],
            FeaturesKey::ASubjectTo0 { .. } => vec![v[2] - (v[0] + v[1])],
            // -1 <= s + c <= 1  ->  [-1 - (s + c), (s + c) - 1] <= 0
            FeaturesKey::ASubjectTo3 { .. } => vec![-1.0 - (v[0] + v[1]), (v[0] + v[1]) - 1.0],
            FeaturesKey::Shared1 => vec![v[0] + v[1] - 10.0],
            FeaturesKey::BMinimize0 => vec![(v[0] - v[1]) * (v[0] - v[1])],
        };
        for (o, w) in want.iter().enumerate() {
            assert!(
                (out.value(o) - w).abs() < 1e-15,
                "{} output {o}: {} vs {w}",
                e.label,
                out.value(o)
            );
        }
    }
    for _ in 0..3 {
        assert!(check_element_derivatives(&game, &pts.vec(s.num_vars(), -1.0, 1.0), 1e-6) > 0);
    }
}

#[test]
fn runtime_checks_report_structural_errors() {
    // x[offset + 1] past the last stage.
    let mut game = features(3);
    game.offset = 3;
    let err = game.structure().unwrap_err();
    assert!(
        matches!(&err, GameError::Structure(m) if m.contains("a.subject_to[4]") && m.contains("stage 4 is outside the stages 0..4")),
        "{err}"
    );
    // x[m] with m past the last stage, in a cost.
    let mut game = features(3);
    game.m = 7;
    let err = game.structure().unwrap_err();
    assert!(
        matches!(&err, GameError::Structure(m) if m.contains("a.minimize[2]")),
        "{err}"
    );
    // A zero horizon.
    let err = features(0).structure().unwrap_err();
    assert!(
        matches!(&err, GameError::InvalidParameter { name, .. } if name == "n"),
        "{err}"
    );
    // Bounds that conflict: lim[1] below the fixed x[0]... is not a conflict
    // (bounds start at k = 1); a negative limit is.
    let mut game = features(2);
    game.lim[2] = -1.0;
    let err = game.structure().unwrap_err();
    assert!(
        matches!(&err, GameError::InvalidParameter { name, reason } if name == "lim" && reason.contains("a.subject_to[1][k=1, j=2]")),
        "{err}"
    );
}

#[test]
fn coinciding_references_are_caught_only_when_they_share_a_variable() {
    let s = Coincide { m: 1, n: 2 }.structure().unwrap();
    s.validate().unwrap();
    // x[m] gathers components 0 and 1, x[n] component 0: three variables.
    assert_eq!(s.elements[0].vars, [2, 3, 4]);
    assert_eq!(s.elements[1].vars, [2, 5]);
    let err = Coincide { m: 2, n: 2 }.structure().unwrap_err();
    assert!(
        matches!(&err, GameError::Structure(m) if m.contains("a.minimize[0]") && m.contains("twice")),
        "{err}"
    );
    // `x[m][0] * x[n][1]` alone never reads one variable twice.
    let s = Disjoint { m: 2, n: 2 }.structure().unwrap();
    s.validate().unwrap();
    assert_eq!(s.elements[0].vars, [4, 5]);
}
