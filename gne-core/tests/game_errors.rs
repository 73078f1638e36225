//! Bad inputs to the game layer give typed errors, never panics.

mod common;

use common::*;
use gne_core::game::{ElementKind, Game, GameError, KktSystem, PlayerLayout, SharedWeights};

#[test]
fn weights_must_be_positive_finite_and_shaped() {
    let structure = ThreeCars::default().structure().unwrap();
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let err = SharedWeights::per_player(&structure, &[1.0, bad, 1.0]).unwrap_err();
        assert!(
            matches!(err, GameError::InvalidWeight { player: 1, row: 0, value } if value.to_bits() == bad.to_bits()),
            "{err:?}"
        );
    }
    assert_eq!(
        SharedWeights::per_player(&structure, &[1.0, 2.0]).unwrap_err(),
        GameError::LengthMismatch {
            what: "per-player shared weights",
            expected: 3,
            found: 2
        }
    );
    assert!(matches!(
        SharedWeights::from_rows(&structure, &[vec![1.0], vec![1.0, 2.0], vec![1.0]]),
        Err(GameError::LengthMismatch {
            expected: 1,
            found: 2,
            ..
        })
    ));
    assert!(matches!(
        SharedWeights::from_rows(&structure, &[vec![1.0], vec![1.0]]),
        Err(GameError::LengthMismatch {
            expected: 3,
            found: 2,
            ..
        })
    ));
    assert!(matches!(
        SharedWeights::from_row_major(2, 3, vec![1.0, 1.0, 1.0, 1.0, -2.0, 1.0]),
        Err(GameError::InvalidWeight {
            player: 1,
            row: 1,
            ..
        })
    ));
    let ok = SharedWeights::from_rows(&structure, &[vec![1.0], vec![2.0], vec![0.5]]).unwrap();
    assert_eq!(ok.weight(2, 0), 0.5);
    assert!(!ok.is_normalized());
    assert!(SharedWeights::normalized(&structure).is_normalized());
    // The message says what to do.
    let msg = SharedWeights::per_player(&structure, &[1.0, 0.0, 1.0])
        .unwrap_err()
        .to_string();
    assert!(msg.contains("positive and finite"), "{msg}");
}

#[test]
fn weights_of_another_game_are_rejected() {
    let cars = ThreeCars::default();
    let structure = cars.structure().unwrap();
    let harker_weights = SharedWeights::normalized(&Harker.structure().unwrap());
    assert!(matches!(
        KktSystem::full(&cars, &structure, &harker_weights),
        Err(GameError::LengthMismatch {
            what: "shared weights (players)",
            ..
        })
    ));
}

#[test]
fn active_sets_and_fixed_points_are_checked() {
    let cars = ThreeCars::default();
    let s = cars.structure().unwrap();
    let w = SharedWeights::normalized(&s);
    let x = vec![0.0; 6];
    assert!(matches!(
        KktSystem::new(&cars, &s, &w, &[], &x),
        Err(GameError::ActivePlayers(_))
    ));
    assert!(matches!(
        KktSystem::new(&cars, &s, &w, &[1, 1], &x),
        Err(GameError::ActivePlayers(_))
    ));
    assert_eq!(
        KktSystem::new(&cars, &s, &w, &[3], &x).err(),
        Some(GameError::UnknownPlayer {
            player: 3,
            num_players: 3
        })
    );
    assert!(matches!(
        KktSystem::new(&cars, &s, &w, &[0], &[0.0; 5]),
        Err(GameError::LengthMismatch {
            expected: 6,
            found: 5,
            ..
        })
    ));
    let mut bad = x.clone();
    bad[4] = f64::NAN;
    assert_eq!(
        KktSystem::new(&cars, &s, &w, &[0], &bad).err(),
        Some(GameError::NonFiniteInput {
            what: "fixed primal point",
            index: 4
        })
    );
    // NaN in an active player's slot is irrelevant: it is not used.
    assert!(KktSystem::new(&cars, &s, &w, &[2], &bad).is_ok());
}

#[test]
fn inconsistent_structures_are_rejected() {
    let cars = ThreeCars::default();
    let good = cars.structure().unwrap();
    let w = SharedWeights::normalized(&good);
    let expect_structure_error =
        |s: &gne_core::game::GameStructure<CarsKey>, needle: &str| match KktSystem::full(
            &cars, s, &w,
        ) {
            Err(GameError::Structure(msg)) => {
                assert!(msg.contains(needle), "`{msg}` lacks `{needle}`")
            }
            Err(other) => panic!("expected a structure error, got {other:?}"),
            Ok(_) => panic!("expected a structure error for `{needle}`"),
        };
    let mut s = good.clone();
    s.elements[0].vars = vec![0, 1, 0];
    expect_structure_error(&s, "twice");
    let mut s = good.clone();
    s.elements[3].vars = vec![0, 9];
    expect_structure_error(&s, "touches variable 9");
    let mut s = good.clone();
    s.elements[1].outputs = 2;
    expect_structure_error(&s, "scalar");
    let mut s = good.clone();
    s.elements[4].kind = ElementKind::Equality { player: 5 };
    expect_structure_error(&s, "player 5");
    let mut s = good.clone();
    s.players[1] = PlayerLayout {
        name: "car2".into(),
        vars: 3..4,
    };
    expect_structure_error(&s, "tile");
    let mut s = good.clone();
    s.lower[2] = 3.0;
    s.upper[2] = 1.0;
    expect_structure_error(&s, "empty");
    let mut s = good.clone();
    s.upper.pop();
    expect_structure_error(&s, "upper bounds");
    let mut s = good.clone();
    s.lower[0] = f64::NAN;
    expect_structure_error(&s, "NaN");
    let mut s = good.clone();
    s.blocks[5].offset = 6;
    expect_structure_error(&s, "outside");
    assert!(good.validate().is_ok());
}
