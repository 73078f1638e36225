//! Each figure renders a well-formed SVG with the series and markers its
//! data ask for, counted by parsing the SVG text; empty figures render too,
//! and bad data give errors, not panics.

use std::collections::HashMap;

use gne_examples::plot::{
    AlphaColours, CENTERLINE_COLOUR, CostFigure, CostPoint, EDGE_COLOUR, Figure, HorizonProfile,
    LOSS_COLOUR, MonteCarloFigure, MonteCarloPanel, NORMALIZED_COLOUR, PlotError, ProfileFigure,
    StartPoint, TrackOutline, TrajectoryFigure, TrajectoryLine, Verdict, WIN_COLOUR, WinRateFigure,
    WinRatePoint, WinRateSeries, series_colour,
};
use plotters::style::RGBColor;

/// One SVG element: its tag name and attributes.
struct Element {
    tag: String,
    attrs: HashMap<String, String>,
}

/// Tags and attributes of every element, after checking that the document
/// is one `<svg>` element whose `<text>` elements are all closed.
fn parse(svg: &str) -> Vec<Element> {
    let trimmed = svg.trim();
    assert!(trimmed.starts_with("<svg"), "not an SVG document");
    assert!(trimmed.ends_with("</svg>"), "SVG document is not closed");
    assert_eq!(
        svg.matches("<text").count(),
        svg.matches("</text>").count(),
        "unclosed <text>"
    );
    let mut elements = Vec::new();
    for chunk in svg.split('<').skip(1) {
        if chunk.starts_with('/') {
            continue;
        }
        let end = chunk.find('>').expect("tag without '>'");
        let body = &chunk[..end];
        let tag: String = body
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric())
            .collect();
        let mut attrs = HashMap::new();
        let mut rest = &body[tag.len()..];
        while let Some(eq) = rest.find("=\"") {
            let name = rest[..eq].trim().to_string();
            let after = &rest[eq + 2..];
            let close = after.find('"').expect("unterminated attribute");
            attrs.insert(name, after[..close].to_string());
            rest = &after[close + 1..];
        }
        elements.push(Element { tag, attrs });
    }
    elements
}

fn hex(c: RGBColor) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

/// Elements with this tag whose attribute `attr` is colour `c`.
fn count(elements: &[Element], tag: &str, attr: &str, c: RGBColor) -> usize {
    let want = hex(c);
    elements
        .iter()
        .filter(|e| e.tag == tag && e.attrs.get(attr) == Some(&want))
        .count()
}

/// Text content of every `<text>` element.
fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .map(|t| {
            let start = t.find('>').unwrap() + 1;
            let end = t.find("</text>").unwrap();
            t[start..end].trim().to_string()
        })
        .collect()
}

fn straight_outline() -> TrackOutline {
    let line = |y: f64| (0..=10).map(|i| [i as f64 * 0.5, y]).collect::<Vec<_>>();
    TrackOutline {
        centerline: line(0.0),
        left: line(0.55),
        right: line(-0.55),
    }
}

#[test]
fn trajectory_figure_has_one_line_per_trajectory_and_one_legend_entry_per_alpha() {
    let path = |y0: f64| vec![[0.0, y0], [1.0, y0 + 0.1], [2.0, y0]];
    let figure = TrajectoryFigure {
        title: "straight".into(),
        outline: straight_outline(),
        trajectories: vec![
            TrajectoryLine {
                alpha: 1.0,
                car: 0,
                points: path(0.0),
            },
            TrajectoryLine {
                alpha: 1.0,
                car: 1,
                points: path(0.2),
            },
            TrajectoryLine {
                alpha: 0.05,
                car: 0,
                points: path(-0.2),
            },
            TrajectoryLine {
                alpha: 0.05,
                car: 1,
                points: path(0.3),
            },
            TrajectoryLine {
                alpha: 20.0,
                car: 1,
                points: path(-0.3),
            },
        ],
    };
    let svg = figure.render_svg().unwrap();
    let elements = parse(&svg);
    let colours = AlphaColours::new([1.0, 0.05, 20.0]);
    assert_eq!(colours.colour(1.0), NORMALIZED_COLOUR);
    // Per alpha: its trajectories plus one legend sample.
    for (alpha, lines, circles, triangles) in [(1.0, 2, 1, 1), (0.05, 2, 1, 1), (20.0, 1, 0, 1)] {
        let c = colours.colour(alpha);
        assert_eq!(
            count(&elements, "polyline", "stroke", c),
            lines + 1,
            "alpha {alpha}"
        );
        assert_eq!(
            count(&elements, "circle", "fill", c),
            circles,
            "alpha {alpha}"
        );
        assert_eq!(
            count(&elements, "polygon", "fill", c),
            triangles,
            "alpha {alpha}"
        );
    }
    assert_eq!(count(&elements, "polyline", "stroke", CENTERLINE_COLOUR), 1);
    assert_eq!(count(&elements, "polyline", "stroke", EDGE_COLOUR), 2);
    let texts = texts(&svg);
    for label in ["alpha = 1", "alpha = 0.05", "alpha = 20", "straight"] {
        assert_eq!(texts.iter().filter(|t| *t == label).count(), 1, "{label}");
    }
}

#[test]
fn alpha_colours_run_from_red_to_cyan() {
    let colours = AlphaColours::new([0.05, 1.0, 20.0]);
    let small = colours.colour(0.05);
    let large = colours.colour(20.0);
    assert!(
        small.0 > 200 && small.2 < 60,
        "smallest alpha is red: {small:?}"
    );
    assert!(
        large.0 < 30 && large.2 > 180,
        "largest alpha is cyan: {large:?}"
    );
}

#[test]
fn monte_carlo_figure_marks_each_start_green_or_red() {
    let start = |x: f64, win: bool| StartPoint {
        position: [x, 0.1],
        win,
    };
    let figure = MonteCarloFigure {
        outline: straight_outline(),
        panels: vec![
            MonteCarloPanel {
                title: "A".into(),
                starts: vec![start(0.5, true), start(1.0, false), start(1.5, true)],
            },
            MonteCarloPanel {
                title: "B".into(),
                starts: vec![
                    start(0.5, true),
                    start(1.0, true),
                    start(1.5, true),
                    start(2.0, false),
                ],
            },
        ],
    };
    let svg = figure.render_svg().unwrap();
    let elements = parse(&svg);
    assert_eq!(count(&elements, "circle", "fill", WIN_COLOUR), 5);
    assert_eq!(count(&elements, "circle", "fill", LOSS_COLOUR), 2);
    // Each panel draws the track.
    assert_eq!(count(&elements, "polyline", "stroke", EDGE_COLOUR), 4);
    let texts = texts(&svg);
    assert!(texts.contains(&"A: 2/3 wins".to_string()), "{texts:?}");
    assert!(texts.contains(&"B: 3/4 wins".to_string()), "{texts:?}");
}

#[test]
fn win_rate_figure_has_a_line_markers_and_capped_bars_per_series() {
    let point = |alpha: f64, rate: f64| WinRatePoint {
        alpha,
        rate,
        ci95: [rate - 0.1, rate + 0.1],
    };
    let alphas = [0.05, 0.2, 1.0, 5.0];
    let figure = WinRateFigure {
        title: "grid".into(),
        series: vec![
            WinRateSeries {
                label: "2 s".into(),
                points: alphas.map(|a| point(a, 0.3)).to_vec(),
            },
            WinRateSeries {
                label: "4 s".into(),
                points: alphas.map(|a| point(a, 0.5)).to_vec(),
            },
            WinRateSeries {
                label: "6 s".into(),
                points: vec![point(1.0, 0.7)],
            },
        ],
    };
    let svg = figure.render_svg().unwrap();
    let elements = parse(&svg);
    for (i, points) in [4usize, 4, 1].into_iter().enumerate() {
        let c = series_colour(i);
        assert_eq!(count(&elements, "circle", "fill", c), points, "series {i}");
        // Line + legend sample + per point a bar and two caps.
        assert_eq!(
            count(&elements, "polyline", "stroke", c),
            2 + 3 * points,
            "series {i}"
        );
    }
    let texts = texts(&svg);
    for label in ["2 s", "4 s", "6 s"] {
        assert!(texts.contains(&label.to_string()), "{label}");
    }
}

#[test]
fn cost_figure_colours_points_by_branch_and_marks_the_normalized_solution() {
    let p = |alpha: f64, branch: usize| CostPoint {
        alpha,
        costs: [alpha.ln(), -alpha.ln()],
        branch,
        verdict: Verdict::Certified,
    };
    let figure = CostFigure {
        title: "curve".into(),
        points: vec![p(0.05, 0), p(0.5, 0), p(2.0, 0), p(12.0, 1), p(20.0, 1)],
        normalized: Some([0.0, 0.0]),
    };
    let svg = figure.render_svg().unwrap();
    let elements = parse(&svg);
    // Two panels; per panel each branch's points plus a legend sample.
    assert_eq!(
        count(&elements, "circle", "fill", series_colour(0)),
        2 * (3 + 1)
    );
    assert_eq!(
        count(&elements, "circle", "fill", series_colour(1)),
        2 * (2 + 1)
    );
    // The normalized cross (two strokes) and its legend sample, per panel.
    assert_eq!(
        count(&elements, "line", "stroke", NORMALIZED_COLOUR),
        2 * 2 * 2
    );
    let texts = texts(&svg);
    assert_eq!(
        texts
            .iter()
            .filter(|t| *t == "normalized (alpha = 1)")
            .count(),
        2
    );
    assert!(texts.contains(&"curve: cost of car 2".to_string()));
}

#[test]
fn cost_figure_marks_rejected_points_by_the_kind_of_rejection() {
    let p = |alpha: f64, branch: usize, verdict: Verdict| CostPoint {
        alpha,
        costs: [alpha, 1.0 / alpha],
        branch,
        verdict,
    };
    let figure = CostFigure {
        title: "straight".into(),
        points: vec![
            p(0.5, 0, Verdict::Certified),
            p(4.0, 0, Verdict::LocalOnly),
            p(8.0, 0, Verdict::LocalOnly),
            p(6.0, 1, Verdict::NotLocal),
        ],
        normalized: None,
    };
    let svg = figure.render_svg().unwrap();
    let elements = parse(&svg);
    // Per panel: the certified point and the branch's legend sample filled;
    // two hollow circles; one cross (two strokes) in branch 1's colour.
    assert_eq!(count(&elements, "circle", "fill", series_colour(0)), 2 * 2);
    assert_eq!(
        count(&elements, "circle", "stroke", series_colour(0)),
        2 * 2
    );
    assert_eq!(count(&elements, "line", "stroke", series_colour(1)), 2 * 2);
    let texts = texts(&svg);
    for label in [
        "rejected: local only (another start improves)",
        "rejected: not a local equilibrium",
    ] {
        assert_eq!(texts.iter().filter(|t| *t == label).count(), 2, "{label}");
    }
    // Without rejected points there are no rejection legends.
    let certified = CostFigure {
        points: vec![p(0.5, 0, Verdict::Certified)],
        ..figure
    };
    let svg = certified.render_svg().unwrap();
    assert!(!svg.contains("rejected:"));
}

#[test]
fn profile_figure_draws_each_profile_in_its_car_column() {
    let mut profiles = Vec::new();
    for alpha in [0.05, 1.0, 20.0] {
        for car in 0..2 {
            profiles.push(HorizonProfile {
                alpha,
                car,
                speed: (0..=10).map(|k| 2.0 + 0.05 * k as f64).collect(),
                steering: (0..10).map(|k| 0.01 * k as f64 * alpha.ln()).collect(),
            });
        }
    }
    // A fourth alpha for car 2 only.
    profiles.push(HorizonProfile {
        alpha: 3.0,
        car: 1,
        speed: vec![2.0; 11],
        steering: vec![0.0; 10],
    });
    let figure = ProfileFigure {
        title: "straight".into(),
        dt: 0.1,
        profiles,
    };
    let svg = figure.render_svg().unwrap();
    let elements = parse(&svg);
    let colours = AlphaColours::new([0.05, 1.0, 20.0, 3.0]);
    // Speed and steering panel per car with a profile, plus a legend sample
    // in each car's speed panel.
    for (alpha, cars) in [(0.05, 2), (1.0, 2), (20.0, 2), (3.0, 1)] {
        let c = colours.colour(alpha);
        assert_eq!(
            count(&elements, "polyline", "stroke", c),
            cars * 3,
            "alpha {alpha}"
        );
    }
}

#[test]
fn empty_figures_render_valid_svg() {
    let figures: Vec<Box<dyn Figure>> = vec![
        Box::new(TrajectoryFigure::default()),
        Box::new(MonteCarloFigure::default()),
        Box::new(MonteCarloFigure {
            outline: TrackOutline::default(),
            panels: vec![MonteCarloPanel::default()],
        }),
        Box::new(WinRateFigure::default()),
        Box::new(WinRateFigure {
            title: String::new(),
            series: vec![WinRateSeries::default()],
        }),
        Box::new(CostFigure::default()),
        Box::new(ProfileFigure {
            title: String::new(),
            dt: 0.1,
            profiles: vec![],
        }),
        Box::new(ProfileFigure {
            title: String::new(),
            dt: 0.1,
            profiles: vec![HorizonProfile {
                alpha: 1.0,
                car: 0,
                speed: vec![],
                steering: vec![],
            }],
        }),
    ];
    for (i, f) in figures.iter().enumerate() {
        let svg = f.render_svg().unwrap_or_else(|e| panic!("figure {i}: {e}"));
        assert!(!parse(&svg).is_empty(), "figure {i}");
    }
}

#[test]
fn bad_data_are_errors() {
    let nan_point = TrajectoryFigure {
        trajectories: vec![TrajectoryLine {
            alpha: 1.0,
            car: 0,
            points: vec![[0.0, f64::NAN]],
        }],
        ..Default::default()
    };
    assert!(matches!(
        nan_point.render_svg(),
        Err(PlotError::InvalidData { .. })
    ));
    let zero_alpha = WinRateFigure {
        title: String::new(),
        series: vec![WinRateSeries {
            label: "x".into(),
            points: vec![WinRatePoint {
                alpha: 0.0,
                rate: 0.5,
                ci95: [0.4, 0.6],
            }],
        }],
    };
    let err = zero_alpha.render_svg().unwrap_err();
    assert!(err.to_string().contains("alpha = 0"), "{err}");
    let bad_dt = ProfileFigure {
        title: String::new(),
        dt: 0.0,
        profiles: vec![],
    };
    assert!(matches!(
        bad_dt.render_svg(),
        Err(PlotError::InvalidData { .. })
    ));
    let bad_car = ProfileFigure {
        title: String::new(),
        dt: 0.1,
        profiles: vec![HorizonProfile {
            alpha: 1.0,
            car: 2,
            speed: vec![1.0],
            steering: vec![],
        }],
    };
    assert!(matches!(
        bad_car.render_svg(),
        Err(PlotError::InvalidData { .. })
    ));
}

#[test]
fn write_svg_writes_the_rendered_document() {
    let dir = std::env::temp_dir().join(format!("gne-plot-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let figure = MonteCarloFigure {
        outline: straight_outline(),
        panels: vec![MonteCarloPanel {
            title: "A".into(),
            starts: vec![StartPoint {
                position: [1.0, 0.0],
                win: true,
            }],
        }],
    };
    let path = dir.join("mc.svg");
    figure.write_svg(&path).unwrap();
    let written = std::fs::read_to_string(&path).unwrap();
    assert_eq!(written, figure.render_svg().unwrap());
    let missing = dir.join("no-such-dir").join("mc.svg");
    assert!(matches!(
        figure.write_svg(&missing),
        Err(PlotError::Io { .. })
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn any_game_draws_one_colour_per_player() {
    use gne_core::game::{GameSolver, SharedWeights, Start};
    use gne_examples::games::three_cars::ThreeCars;
    use gne_examples::plot::{PathsFigure, PlotError, series_colour};

    let mut solver = GameSolver::new(ThreeCars::default());
    let weights = SharedWeights::normalized(solver.structure().unwrap());
    let eq = solver.solve(&weights, Start::Cold).unwrap();
    let g = solver.game();
    let lanes = |p: &gne_examples::games::three_cars::ThreeCarsProfile| {
        vec![
            vec![[g.x0[0], 0.0], [p.car1.x, 0.0]],
            vec![[g.x0[1], 1.0], [p.car2.x, 1.0]],
            vec![[g.x0[2], 1.2], [p.car3.x, 1.2]],
        ]
    };
    let figure = PathsFigure::from_solution("three cars", g, &eq, lanes).unwrap();
    // The paths end where the solution puts the cars.
    assert_eq!(figure.paths[1].points[1][0], eq.x[2]);
    let svg = figure.render_svg().unwrap();
    for (i, name) in ["car1", "car2", "car3"].iter().enumerate() {
        assert!(svg.contains(name), "legend entry {name}");
        let c = series_colour(i);
        let hex = format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2);
        assert!(svg.to_uppercase().contains(&hex), "colour {hex} of {name}");
    }
    // One path per player, and finite points.
    let two = PathsFigure::from_solution("x", g, &eq, |p| lanes(p)[..2].to_vec());
    assert!(matches!(two, Err(PlotError::InvalidData { .. })));
    let mut bad = figure.clone();
    bad.paths[0].points[0][1] = f64::NAN;
    assert!(matches!(
        bad.render_svg(),
        Err(PlotError::InvalidData { .. })
    ));
}
