//! Bad segment lists get typed errors that say what is wrong; descriptions
//! round-trip through JSON.

use gne_examples::track::{Segment, Track, TrackDescription, TrackError};
use std::f64::consts::PI;

fn open(segments: &[Segment]) -> Result<Track, TrackError> {
    Track::open(segments)
}

#[test]
fn invalid_segments_are_rejected_with_their_index() {
    assert_eq!(open(&[]).unwrap_err(), TrackError::Empty);
    let ok = Segment::straight(1.0);
    match open(&[ok, Segment::straight(f64::NAN)]) {
        Err(TrackError::NonFiniteLength { index: 1, .. }) => {}
        other => panic!("{other:?}"),
    }
    match open(&[Segment::straight(f64::INFINITY)]) {
        Err(TrackError::NonFiniteLength { index: 0, .. }) => {}
        other => panic!("{other:?}"),
    }
    for bad in [0.0, -2.0] {
        match open(&[ok, ok, Segment::straight(bad)]) {
            Err(TrackError::NonPositiveLength { index: 2, length }) => assert_eq!(length, bad),
            other => panic!("{other:?}"),
        }
    }
    for bad in [f64::NAN, f64::INFINITY] {
        match open(&[Segment::arc(1.0, bad)]) {
            Err(TrackError::NonFiniteRadius { index: 0, .. }) => {}
            other => panic!("{other:?}"),
        }
    }
    for tight in [0.55, -0.3, 1e-9] {
        match open(&[ok, Segment::arc(1.0, tight)]) {
            Err(TrackError::RadiusBelowHalfWidth {
                index: 1,
                half_width,
                ..
            }) => {
                assert_eq!(half_width, 0.55)
            }
            other => panic!("{other:?}"),
        }
    }
    // Just above the half-width is fine.
    assert!(open(&[Segment::arc(1.0, -0.56)]).is_ok());
}

#[test]
fn invalid_widths_are_rejected() {
    let mut desc = TrackDescription::new("t", vec![Segment::straight(1.0)], false);
    desc.half_width = -1.0;
    assert_eq!(
        Track::from_description(&desc).unwrap_err(),
        TrackError::InvalidHalfWidth(-1.0)
    );
    desc.half_width = 0.55;
    desc.smoothing_width = f64::NAN;
    assert!(matches!(
        Track::from_description(&desc),
        Err(TrackError::InvalidSmoothingWidth(w)) if w.is_nan()
    ));
    desc.smoothing_width = 1e-9;
    assert!(matches!(
        Track::from_description(&desc),
        Err(TrackError::TableTooLarge { .. })
    ));
}

#[test]
fn closed_lists_must_close() {
    // Turns by pi only.
    let half = [Segment::straight(2.0), Segment::arc(PI, 1.0)];
    match Track::closed(&half) {
        Err(TrackError::HeadingNotClosed { turning, mismatch }) => {
            assert!((turning - PI).abs() < 1e-12 && (mismatch - PI).abs() < 1e-12)
        }
        other => panic!("{other:?}"),
    }
    // Turns by 2 pi but the straights differ: ends 1.0 away from the start.
    let lopsided = [
        Segment::straight(2.0),
        Segment::arc(PI, 1.0),
        Segment::straight(1.0),
        Segment::arc(PI, 1.0),
    ];
    match Track::closed(&lopsided) {
        Err(TrackError::PositionNotClosed { gap, .. }) => assert!((gap - 1.0).abs() < 1e-9),
        other => panic!("{other:?}"),
    }
    // The same list is a fine open track, and a fine oval once the straights match.
    assert!(Track::open(&lopsided).is_ok());
    let oval = [
        Segment::straight(2.0),
        Segment::arc(PI, 1.0),
        Segment::straight(2.0),
        Segment::arc(PI, 1.0),
    ];
    let track = Track::closed(&oval).unwrap();
    assert!(track.is_closed());
    assert!((track.length() - (4.0 + 2.0 * PI)).abs() < 1e-12);
    // Joins: 2, 2 + pi, 4 + pi, and 0 (last arc -> first straight).
    assert_eq!(track.boundaries().len(), 4);
}

#[test]
fn error_messages_say_what_to_do() {
    let msg = open(&[Segment::arc(1.0, 0.2)]).unwrap_err().to_string();
    assert!(
        msg.contains("segment 0") && msg.contains("|radius| > 0.55"),
        "{msg}"
    );
    let msg = open(&[Segment::straight(-1.0)]).unwrap_err().to_string();
    assert!(msg.contains("positive"), "{msg}");
}

#[test]
fn tracks_round_trip_through_json() {
    let track = Track::l_track();
    let json = serde_json::to_string(&track).unwrap();
    assert!(json.contains("\"l-track\"") && json.contains("1.1525"));
    let back: Track = serde_json::from_str(&json).unwrap();
    assert_eq!(back.description(), track.description());
    assert_eq!(back.centerline(7.3), track.centerline(7.3));
    // Width fields default; an invalid description fails to deserialize.
    let minimal = r#"{"segments":[{"length":1.0,"radius":0.0}],"closed":false}"#;
    let t: Track = serde_json::from_str(minimal).unwrap();
    assert_eq!((t.half_width(), t.smoothing_width()), (0.55, 0.05));
    let bad = r#"{"segments":[{"length":-1.0,"radius":0.0}],"closed":false}"#;
    let err = serde_json::from_str::<Track>(bad).unwrap_err().to_string();
    assert!(err.contains("positive"), "{err}");
}
