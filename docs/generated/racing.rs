// The expansion of the `game!` invocation in `gne-examples/src/racing/game.rs`,
// pretty-printed. Generated; do not edit. A test checks that it matches
// what the macro emits; regenerate with
//     GNE_BLESS=1 cargo test -p gne-tests --test generated_docs
//
// The game as written:
//
// game! {
//     /// Two cars racing on a track: maximise your progress relative to the
//     /// other car's over the horizon, with little input effort, without
//     /// coming closer than `d_safe`.
//     #[derive(Clone)]
//     pub struct RacingGame {
//         params {
//             /// Number of stages `N`.
//             horizon: usize,
//             /// Time step of one stage (s).
//             dt: f64,
//             /// Weight of the input effort.
//             beta_u: f64,
//             /// Safety distance (m).
//             d_safe: f64,
//             /// Top speed of each car (m/s).
//             v_max: [f64; 2],
//             /// Half-width of the drivable corridor for the car's centre (m).
//             half_width: f64,
//             /// Acceleration limit (m/s^2), symmetric.
//             accel_limit: f64,
//             /// Steering limit (rad), symmetric.
//             steer_limit: f64,
//             /// Current state `[v, e_psi, s, e_y, X, Y]` of each car.
//             init: [[f64; 6]; 2],
//             /// The track.
//             track: Track,
//         }
//         players car[i] for i in 0..2 {
//             state x: [6] over 0..=horizon, x[0] = init[i];
//             input u: [2] over 0..horizon;
//             minimize {
//                 -x[horizon][2] + car[1 - i].x[horizon][2];
//                 for k in 0..horizon { (u[k][0] * u[k][0] + u[k][1] * u[k][1]) * (beta_u / 2.0) }
//             }
//             subject_to {
//                 for k in 0..horizon { x[k + 1] == rk4_step(&track, &x[k], &u[k], dt); }
//                 for k in 0..horizon {
//                     -accel_limit <= u[k][0] <= accel_limit;
//                     -steer_limit <= u[k][1] <= steer_limit;
//                 }
//                 for k in 1..=horizon {
//                     0.0 <= x[k][0] <= v_max[i];
//                     -half_width <= x[k][3] <= half_width;
//                 }
//             }
//         }
//         shared {
//             for k in 1..=horizon {
//                 (car[0].x[k][4] - car[1].x[k][4]) * (car[0].x[k][4] - car[1].x[k][4])
//                     + (car[0].x[k][5] - car[1].x[k][5]) * (car[0].x[k][5] - car[1].x[k][5])
//                     >= d_safe * d_safe;
//             }
//         }
//     }
// }

/// Two cars racing on a track: maximise your progress relative to the
/// other car's over the horizon, with little input effort, without
/// coming closer than `d_safe`.
#[derive(Clone)]
pub struct RacingGame {
    /// Number of stages `N`.
    pub horizon: usize,
    /// Time step of one stage (s).
    pub dt: f64,
    /// Weight of the input effort.
    pub beta_u: f64,
    /// Safety distance (m).
    pub d_safe: f64,
    /// Top speed of each car (m/s).
    pub v_max: [f64; 2],
    /// Half-width of the drivable corridor for the car's centre (m).
    pub half_width: f64,
    /// Acceleration limit (m/s^2), symmetric.
    pub accel_limit: f64,
    /// Steering limit (rad), symmetric.
    pub steer_limit: f64,
    /// Current state `[v, e_psi, s, e_y, X, Y]` of each car.
    pub init: [[f64; 6]; 2],
    /// The track.
    pub track: Track,
}
/// Identifies one element (cost term or constraint) of [`RacingGame`]: which statement, and the values of its player index and loop variables.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RacingGameKey {
    /// `car[i].minimize[0]`: `-x[horizon][2] + car[1 - i].x[horizon][2]`
    CarMinimize0 {
        /// Value of `i`.
        i: usize,
    },
    /// `car[i].minimize[1][k]`: `(u[k][0] * u[k][0] + u[k][1] * u[k][1]) * (beta_u / 2.0)`
    CarMinimize1 {
        /// Value of `i`.
        i: usize,
        /// Value of `k`.
        k: usize,
    },
    /// `car[i].subject_to[0][k]`: `x[k + 1] == rk4_step(&track, &x[k], &u[k], dt)`
    CarSubjectTo0 {
        /// Value of `i`.
        i: usize,
        /// Value of `k`.
        k: usize,
    },
    /// `shared[0][k]`: `(car[0].x[k][4] - car[1].x[k][4]) * (car[0].x[k][4] - car[1].x[k][4]) + (car[0].x[k][5] - car[1].x[k][5]) * (car[0].x[k][5] - car[1].x[k][5]) >= d_safe * d_safe`
    Shared0 {
        /// Value of `k`.
        k: usize,
    },
}
/// The decision variables of player `car[i]` of [`RacingGame`].
#[derive(Debug, Clone, PartialEq)]
pub struct RacingGameCarProfile {
    /// `x`, one entry per stage of `0..=horizon` (entry `n` is stage `n` plus the range's start).
    pub x: ::std::vec::Vec<[f64; 6usize]>,
    /// `u`, one entry per stage of `0..horizon` (entry `n` is stage `n` plus the range's start).
    pub u: ::std::vec::Vec<[f64; 2usize]>,
}
/// A primal vector of [`RacingGame`] read player by player (see `RacingGame::profile`).
#[derive(Debug, Clone, PartialEq)]
pub struct RacingGameProfile {
    /// Players `car[0]` to `car[1]`.
    pub car: [RacingGameCarProfile; 2usize],
}
/// The multipliers of player `car`'s own constraints in [`RacingGame`] (`mu` of equalities, `lambda >= 0` of inequalities).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RacingGameCarMultipliers {
    /// `x[k + 1] == rk4_step(&track, &x[k], &u[k], dt)`: one entry per element (its loops in order; a statement split in cases, case by case), 6 multipliers each.
    pub subject_to_0: ::std::vec::Vec<[f64; 6usize]>,
}
/// The fictitious multipliers `sigma >= 0` of the shared constraints of [`RacingGame`]: player `i`'s own is `A_i sigma`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RacingGameSharedMultipliers {
    /// `(car[0].x[k][4] - car[1].x[k][4]) * (car[0].x[k][4] - car[1].x[k][4]) + (car[0].x[k][5] - car[1].x[k][5]) * (car[0].x[k][5] - car[1].x[k][5]) >= d_safe * d_safe`: one entry per element (its loops in order; a statement split in cases, case by case), one multiplier each.
    pub shared_0: ::std::vec::Vec<f64>,
}
/// The multipliers of a solution of [`RacingGame`] (see `RacingGame::multipliers`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RacingGameMultipliers {
    /// Each player's own constraints.
    pub car: [RacingGameCarMultipliers; 2usize],
    /// The shared constraints.
    pub shared: RacingGameSharedMultipliers,
}
#[allow(
    unused_variables,
    unused_parens,
    unused_braces,
    dead_code,
    non_camel_case_types,
    clippy::all
)]
const _: () = {
    /// Where each simple bound comes from: (statement, parameters it reads).
    static __GNE_BOUND_SOURCES: [(&str, &str); 5usize] = [
        ("car[i].declaration `x[0] = init[i]`", "init"),
        ("car[i].subject_to `-accel_limit <= u[k][0] <= accel_limit`", "accel_limit"),
        ("car[i].subject_to `-steer_limit <= u[k][1] <= steer_limit`", "steer_limit"),
        ("car[i].subject_to `0.0 <= x[k][0] <= v_max[i]`", "v_max"),
        ("car[i].subject_to `-half_width <= x[k][3] <= half_width`", "half_width"),
    ];
    /// Offsets of every variable block for the current parameters.
    struct __GneLayout {
        num_vars: usize,
        g0_players: [(usize, usize); 2usize],
        g0_v0: [(usize, usize, usize); 2usize],
        g0_v1: [(usize, usize, usize); 2usize],
    }
    impl __GneLayout {
        fn players(&self) -> ::std::vec::Vec<::gne_core::game::PlayerLayout> {
            let mut players = ::std::vec::Vec::with_capacity(2usize);
            for i in 0..2usize {
                let (start, end) = self.g0_players[i];
                players
                    .push(::gne_core::game::PlayerLayout {
                        name: ::std::format!("car[{}]", i),
                        vars: start..end,
                    });
            }
            players
        }
        fn blocks(&self) -> ::std::vec::Vec<::gne_core::game::VariableBlock> {
            let mut blocks = ::std::vec::Vec::new();
            for i in 0..2usize {
                let (offset, first, end) = self.g0_v0[i];
                blocks
                    .push(::gne_core::game::VariableBlock {
                        player: 0usize + i,
                        name: ::std::string::String::from("x"),
                        offset,
                        dim: 6usize,
                        stages: first..end,
                    });
                let (offset, first, end) = self.g0_v1[i];
                blocks
                    .push(::gne_core::game::VariableBlock {
                        player: 0usize + i,
                        name: ::std::string::String::from("u"),
                        offset,
                        dim: 2usize,
                        stages: first..end,
                    });
            }
            blocks
        }
    }
    fn __gne_layout(
        __gne_game: &RacingGame,
    ) -> ::core::result::Result<__GneLayout, ::gne_core::game::GameError> {
        let mut __gne_off: usize = 0;
        let mut g0_players = [(0usize, 0usize); 2usize];
        let mut g0_v0 = [(0usize, 0usize, 0usize); 2usize];
        let mut g0_v1 = [(0usize, 0usize, 0usize); 2usize];
        for i in 0..2usize {
            let __gne_first = __gne_off;
            let __gne_s0: usize = 0;
            let __gne_s1: usize = ::core::primitive::usize::checked_add(
                    __gne_game.horizon,
                    1,
                )
                .ok_or_else(|| ::gne_core::game::GameError::Structure(
                    ::std::string::String::from("a stage range overflows usize"),
                ))?;
            if __gne_s1 <= __gne_s0 {
                return ::core::result::Result::Err(::gne_core::game::GameError::InvalidParameter {
                    name: ::std::string::String::from("horizon"),
                    reason: ::std::format!(
                        "car[{}].x is over `0..=horizon` = {}..{}, which has no stages; a horizon must be at least one stage",
                        i, __gne_s0, __gne_s1
                    ),
                });
            }
            g0_v0[i] = ::gne_core::__private::block(
                &mut __gne_off,
                __gne_s0,
                __gne_s1,
                6usize,
            )?;
            let __gne_s0: usize = 0;
            let __gne_s1: usize = __gne_game.horizon;
            if __gne_s1 <= __gne_s0 {
                return ::core::result::Result::Err(::gne_core::game::GameError::InvalidParameter {
                    name: ::std::string::String::from("horizon"),
                    reason: ::std::format!(
                        "car[{}].u is over `0..horizon` = {}..{}, which has no stages; a horizon must be at least one stage",
                        i, __gne_s0, __gne_s1
                    ),
                });
            }
            g0_v1[i] = ::gne_core::__private::block(
                &mut __gne_off,
                __gne_s0,
                __gne_s1,
                2usize,
            )?;
            g0_players[i] = (__gne_first, __gne_off);
        }
        ::core::result::Result::Ok(__GneLayout {
            num_vars: __gne_off,
            g0_players,
            g0_v0,
            g0_v1,
        })
    }
    /// `-x[horizon][2] + car[1 - i].x[horizon][2]`
    struct __ElemCarMinimize0<'a> {
        __gne_game: &'a RacingGame,
        i: usize,
    }
    impl ::gne_core::element::ElementFn<2usize, 1usize> for __ElemCarMinimize0<'_> {
        #[inline]
        fn eval<D: ::gne_core::num_dual::DualNum<Primitive = f64> + Copy>(
            &self,
            __gne_v: &[D; 2usize],
        ) -> [D; 1usize] {
            let __gne_game: &RacingGame = self.__gne_game;
            let i: usize = self.i;
            let __gne_s0: D = __gne_v[0usize];
            let __gne_s1: D = __gne_v[1usize];
            [-__gne_s0 + __gne_s1]
        }
    }
    /// `(u[k][0] * u[k][0] + u[k][1] * u[k][1]) * (beta_u / 2.0)`
    struct __ElemCarMinimize1<'a> {
        __gne_game: &'a RacingGame,
        i: usize,
        k: usize,
    }
    impl ::gne_core::element::ElementFn<2usize, 1usize> for __ElemCarMinimize1<'_> {
        #[inline]
        fn eval<D: ::gne_core::num_dual::DualNum<Primitive = f64> + Copy>(
            &self,
            __gne_v: &[D; 2usize],
        ) -> [D; 1usize] {
            let __gne_game: &RacingGame = self.__gne_game;
            let i: usize = self.i;
            let k: usize = self.k;
            let __gne_s0: D = __gne_v[0usize];
            let __gne_s1: D = __gne_v[1usize];
            [(__gne_s0 * __gne_s0 + __gne_s1 * __gne_s1) * (__gne_game.beta_u / 2.0)]
        }
    }
    impl __ElemCarMinimize1<'_> {
        #[inline]
        fn eval_param(
            &self,
            __gne_v: &[::gne_core::parameter::ParamDual<2usize>; 2usize],
            __gne_entry: ::gne_core::game::ParameterEntry,
        ) -> [::gne_core::parameter::ParamDual<2usize>; 1usize] {
            use ::gne_core::num_dual::DualNum as _;
            type D = ::gne_core::parameter::ParamDual<2usize>;
            let __gne_game: &RacingGame = self.__gne_game;
            let i: usize = self.i;
            let k: usize = self.k;
            let __gne_s0: D = __gne_v[0usize];
            let __gne_s1: D = __gne_v[1usize];
            let __gne_p_beta_u = ::gne_core::parameter::scalar::<
                2usize,
            >(__gne_game.beta_u, 1usize, __gne_entry);
            [(__gne_s0 * __gne_s0 + __gne_s1 * __gne_s1) * (__gne_p_beta_u / 2.0)]
        }
    }
    /// `x[k + 1] == rk4_step(&track, &x[k], &u[k], dt)`
    struct __ElemCarSubjectTo0<'a> {
        __gne_game: &'a RacingGame,
        i: usize,
        k: usize,
    }
    impl ::gne_core::element::SplitElementFn<8usize, 6usize, 6usize>
    for __ElemCarSubjectTo0<'_> {
        #[inline]
        fn eval_nonlinear<D: ::gne_core::num_dual::DualNum<Primitive = f64> + Copy>(
            &self,
            __gne_v: &[D; 8usize],
        ) -> [D; 6usize] {
            let __gne_game: &RacingGame = self.__gne_game;
            let i: usize = self.i;
            let k: usize = self.k;
            let __gne_s1: [D; 6usize] = [
                __gne_v[0usize],
                __gne_v[1usize],
                __gne_v[2usize],
                __gne_v[3usize],
                __gne_v[4usize],
                __gne_v[5usize],
            ];
            let __gne_s2: [D; 2usize] = [__gne_v[6usize], __gne_v[7usize]];
            let __gne_rhs: [D; 6] = rk4_step(
                &__gne_game.track,
                &__gne_s1,
                &__gne_s2,
                __gne_game.dt,
            );
            [
                {
                    let __gne_c: usize = 0usize;
                    -__gne_rhs[__gne_c]
                },
                {
                    let __gne_c: usize = 1usize;
                    -__gne_rhs[__gne_c]
                },
                {
                    let __gne_c: usize = 2usize;
                    -__gne_rhs[__gne_c]
                },
                {
                    let __gne_c: usize = 3usize;
                    -__gne_rhs[__gne_c]
                },
                {
                    let __gne_c: usize = 4usize;
                    -__gne_rhs[__gne_c]
                },
                {
                    let __gne_c: usize = 5usize;
                    -__gne_rhs[__gne_c]
                },
            ]
        }
        fn linear_coefficients(&self) -> [[f64; 6usize]; 6usize] {
            ::core::array::from_fn(|__gne_c| {
                ::core::array::from_fn(|__gne_j| {
                    if __gne_c == __gne_j { 1.0 } else { 0.0 }
                })
            })
        }
    }
    /// `(car[0].x[k][4] - car[1].x[k][4]) * (car[0].x[k][4] - car[1].x[k][4]) + (car[0].x[k][5] - car[1].x[k][5]) * (car[0].x[k][5] - car[1].x[k][5]) >= d_safe * d_safe`
    struct __ElemShared0<'a> {
        __gne_game: &'a RacingGame,
        k: usize,
    }
    impl ::gne_core::element::ElementFn<4usize, 1usize> for __ElemShared0<'_> {
        #[inline]
        fn eval<D: ::gne_core::num_dual::DualNum<Primitive = f64> + Copy>(
            &self,
            __gne_v: &[D; 4usize],
        ) -> [D; 1usize] {
            let __gne_game: &RacingGame = self.__gne_game;
            let k: usize = self.k;
            let __gne_s0: D = __gne_v[0usize];
            let __gne_s1: D = __gne_v[1usize];
            let __gne_s2: D = __gne_v[2usize];
            let __gne_s3: D = __gne_v[3usize];
            [
                D::from(__gne_game.d_safe * __gne_game.d_safe)
                    - ((__gne_s0 - __gne_s2) * (__gne_s0 - __gne_s2)
                        + (__gne_s1 - __gne_s3) * (__gne_s1 - __gne_s3)),
            ]
        }
    }
    impl __ElemShared0<'_> {
        #[inline]
        fn eval_param(
            &self,
            __gne_v: &[::gne_core::parameter::ParamDual<4usize>; 4usize],
            __gne_entry: ::gne_core::game::ParameterEntry,
        ) -> [::gne_core::parameter::ParamDual<4usize>; 1usize] {
            use ::gne_core::num_dual::DualNum as _;
            type D = ::gne_core::parameter::ParamDual<4usize>;
            let __gne_game: &RacingGame = self.__gne_game;
            let k: usize = self.k;
            let __gne_s0: D = __gne_v[0usize];
            let __gne_s1: D = __gne_v[1usize];
            let __gne_s2: D = __gne_v[2usize];
            let __gne_s3: D = __gne_v[3usize];
            let __gne_p_d_safe = ::gne_core::parameter::scalar::<
                4usize,
            >(__gne_game.d_safe, 2usize, __gne_entry);
            [
                D::from(__gne_p_d_safe * __gne_p_d_safe)
                    - ((__gne_s0 - __gne_s2) * (__gne_s0 - __gne_s2)
                        + (__gne_s1 - __gne_s3) * (__gne_s1 - __gne_s3)),
            ]
        }
    }
    /// Evaluates every simple bound statement into `__gne_bounds`.
    fn __gne_write_bounds(
        __gne_game: &RacingGame,
        __gne_layout: &__GneLayout,
        __gne_bounds: &mut ::gne_core::__private::Bounds<'_>,
    ) -> ::core::result::Result<(), ::gne_core::game::GameError> {
        {
            for i in 0..2usize {
                let __gne_what = || {
                    ::std::format!(
                        "{}{}", ::std::format!("car[{}].x[0] = init[i]", i), " (`x[0]`)"
                    )
                };
                let __gne_at: usize = ::gne_core::__private::stage_base(
                    __gne_layout.g0_v0[i],
                    0,
                    6usize,
                    &__gne_what,
                )?;
                let __gne_value: [f64; 6usize] = __gne_game.init[i];
                for __gne_j in 0..6usize {
                    __gne_bounds
                        .apply(
                            __gne_at + __gne_j,
                            ::core::option::Option::Some(__gne_value[__gne_j]),
                            ::core::option::Option::Some(__gne_value[__gne_j]),
                            0usize,
                            &__gne_what,
                        )?;
                }
            }
        }
        {
            for i in 0..2usize {
                let __gne_lo: usize = 0;
                let __gne_hi: usize = __gne_game.horizon;
                for k in __gne_lo..__gne_hi {
                    let __gne_what = || {
                        ::std::format!(
                            "{}{}", ::std::format!("car[{}].subject_to[1][k={}]", i, k),
                            " (`u[k]`)"
                        )
                    };
                    let __gne_at: usize = ::gne_core::__private::stage_base(
                        __gne_layout.g0_v1[i],
                        (k as isize),
                        2usize,
                        &__gne_what,
                    )?;
                    let __gne_lower: f64 = -__gne_game.accel_limit;
                    let __gne_upper: f64 = __gne_game.accel_limit;
                    __gne_bounds
                        .apply(
                            __gne_at + 0usize,
                            ::core::option::Option::Some(__gne_lower),
                            ::core::option::Option::Some(__gne_upper),
                            1usize,
                            &__gne_what,
                        )?;
                }
            }
        }
        {
            for i in 0..2usize {
                let __gne_lo: usize = 0;
                let __gne_hi: usize = __gne_game.horizon;
                for k in __gne_lo..__gne_hi {
                    let __gne_what = || {
                        ::std::format!(
                            "{}{}", ::std::format!("car[{}].subject_to[2][k={}]", i, k),
                            " (`u[k]`)"
                        )
                    };
                    let __gne_at: usize = ::gne_core::__private::stage_base(
                        __gne_layout.g0_v1[i],
                        (k as isize),
                        2usize,
                        &__gne_what,
                    )?;
                    let __gne_lower: f64 = -__gne_game.steer_limit;
                    let __gne_upper: f64 = __gne_game.steer_limit;
                    __gne_bounds
                        .apply(
                            __gne_at + 1usize,
                            ::core::option::Option::Some(__gne_lower),
                            ::core::option::Option::Some(__gne_upper),
                            2usize,
                            &__gne_what,
                        )?;
                }
            }
        }
        {
            for i in 0..2usize {
                let __gne_lo: usize = 1;
                let __gne_hi: usize = __gne_game.horizon;
                for k in __gne_lo..=__gne_hi {
                    let __gne_what = || {
                        ::std::format!(
                            "{}{}", ::std::format!("car[{}].subject_to[3][k={}]", i, k),
                            " (`x[k]`)"
                        )
                    };
                    let __gne_at: usize = ::gne_core::__private::stage_base(
                        __gne_layout.g0_v0[i],
                        (k as isize),
                        6usize,
                        &__gne_what,
                    )?;
                    let __gne_lower: f64 = 0.0;
                    let __gne_upper: f64 = __gne_game.v_max[i];
                    __gne_bounds
                        .apply(
                            __gne_at + 0usize,
                            ::core::option::Option::Some(__gne_lower),
                            ::core::option::Option::Some(__gne_upper),
                            3usize,
                            &__gne_what,
                        )?;
                }
            }
        }
        {
            for i in 0..2usize {
                let __gne_lo: usize = 1;
                let __gne_hi: usize = __gne_game.horizon;
                for k in __gne_lo..=__gne_hi {
                    let __gne_what = || {
                        ::std::format!(
                            "{}{}", ::std::format!("car[{}].subject_to[4][k={}]", i, k),
                            " (`x[k]`)"
                        )
                    };
                    let __gne_at: usize = ::gne_core::__private::stage_base(
                        __gne_layout.g0_v0[i],
                        (k as isize),
                        6usize,
                        &__gne_what,
                    )?;
                    let __gne_lower: f64 = -__gne_game.half_width;
                    let __gne_upper: f64 = __gne_game.half_width;
                    __gne_bounds
                        .apply(
                            __gne_at + 3usize,
                            ::core::option::Option::Some(__gne_lower),
                            ::core::option::Option::Some(__gne_upper),
                            4usize,
                            &__gne_what,
                        )?;
                }
            }
        }
        ::core::result::Result::Ok(())
    }
    impl ::gne_core::game::Game for RacingGame {
        type Key = RacingGameKey;
        fn structure(
            &self,
        ) -> ::core::result::Result<
            ::gne_core::game::GameStructure<RacingGameKey>,
            ::gne_core::game::GameError,
        > {
            let __gne_game = self;
            let __gne_layout = __gne_layout(self)?;
            let mut lower = ::std::vec![0.0; __gne_layout.num_vars];
            let mut upper = ::std::vec![0.0; __gne_layout.num_vars];
            __gne_write_bounds(
                self,
                &__gne_layout,
                &mut ::gne_core::__private::Bounds::new(
                    &mut lower,
                    &mut upper,
                    &__GNE_BOUND_SOURCES,
                ),
            )?;
            let mut __gne_elements = ::std::vec::Vec::with_capacity(4usize);
            {
                for i in 0..2usize {
                    let __gne_what = || ::std::format!("car[{}].minimize[0]", i);
                    let mut __gne_vars = ::std::vec::Vec::with_capacity(2usize);
                    let __gne_b: usize = ::gne_core::__private::stage_base(
                        __gne_layout.g0_v0[i],
                        (__gne_game.horizon as isize),
                        6usize,
                        &__gne_what,
                    )?;
                    __gne_vars.push(__gne_b + 2usize);
                    let __gne_b: usize = ::gne_core::__private::stage_base(
                        __gne_layout.g0_v0[((1 - (i as isize)) as usize)],
                        (__gne_game.horizon as isize),
                        6usize,
                        &__gne_what,
                    )?;
                    __gne_vars.push(__gne_b + 2usize);
                    __gne_elements
                        .push(::gne_core::game::ElementSpec {
                            kind: ::gne_core::game::ElementKind::Cost {
                                player: 0usize + i,
                            },
                            key: RacingGameKey::CarMinimize0 { i },
                            vars: __gne_vars,
                            outputs: 1usize,
                            linear_vars: 0usize,
                            label: __gne_what(),
                            holders: ::gne_core::game::Holders::Readers,
                        });
                }
            }
            {
                for i in 0..2usize {
                    let __gne_lo: usize = 0;
                    let __gne_hi: usize = __gne_game.horizon;
                    for k in __gne_lo..__gne_hi {
                        let __gne_what = || {
                            ::std::format!("car[{}].minimize[1][k={}]", i, k)
                        };
                        let mut __gne_vars = ::std::vec::Vec::with_capacity(2usize);
                        let __gne_b: usize = ::gne_core::__private::stage_base(
                            __gne_layout.g0_v1[i],
                            (k as isize),
                            2usize,
                            &__gne_what,
                        )?;
                        __gne_vars.push(__gne_b + 0usize);
                        let __gne_b: usize = ::gne_core::__private::stage_base(
                            __gne_layout.g0_v1[i],
                            (k as isize),
                            2usize,
                            &__gne_what,
                        )?;
                        __gne_vars.push(__gne_b + 1usize);
                        __gne_elements
                            .push(::gne_core::game::ElementSpec {
                                kind: ::gne_core::game::ElementKind::Cost {
                                    player: 0usize + i,
                                },
                                key: RacingGameKey::CarMinimize1 {
                                    i,
                                    k,
                                },
                                vars: __gne_vars,
                                outputs: 1usize,
                                linear_vars: 0usize,
                                label: __gne_what(),
                                holders: ::gne_core::game::Holders::Readers,
                            });
                    }
                }
            }
            {
                for i in 0..2usize {
                    let __gne_lo: usize = 0;
                    let __gne_hi: usize = __gne_game.horizon;
                    for k in __gne_lo..__gne_hi {
                        let __gne_what = || {
                            ::std::format!("car[{}].subject_to[0][k={}]", i, k)
                        };
                        let mut __gne_vars = ::std::vec::Vec::with_capacity(14usize);
                        let __gne_b: usize = ::gne_core::__private::stage_base(
                            __gne_layout.g0_v0[i],
                            (k as isize),
                            6usize,
                            &__gne_what,
                        )?;
                        __gne_vars.extend(__gne_b..__gne_b + 6usize);
                        let __gne_b: usize = ::gne_core::__private::stage_base(
                            __gne_layout.g0_v1[i],
                            (k as isize),
                            2usize,
                            &__gne_what,
                        )?;
                        __gne_vars.extend(__gne_b..__gne_b + 2usize);
                        let __gne_b: usize = ::gne_core::__private::stage_base(
                            __gne_layout.g0_v0[i],
                            (k as isize) + 1,
                            6usize,
                            &__gne_what,
                        )?;
                        __gne_vars.extend(__gne_b..__gne_b + 6usize);
                        __gne_elements
                            .push(::gne_core::game::ElementSpec {
                                kind: ::gne_core::game::ElementKind::Equality {
                                    player: 0usize + i,
                                },
                                key: RacingGameKey::CarSubjectTo0 {
                                    i,
                                    k,
                                },
                                vars: __gne_vars,
                                outputs: 6usize,
                                linear_vars: 6usize,
                                label: __gne_what(),
                                holders: ::gne_core::game::Holders::Readers,
                            });
                    }
                }
            }
            {
                let __gne_lo: usize = 1;
                let __gne_hi: usize = __gne_game.horizon;
                for k in __gne_lo..=__gne_hi {
                    let __gne_what = || ::std::format!("shared[0][k={}]", k);
                    let mut __gne_vars = ::std::vec::Vec::with_capacity(4usize);
                    let __gne_b: usize = ::gne_core::__private::stage_base(
                        __gne_layout.g0_v0[((0) as usize)],
                        (k as isize),
                        6usize,
                        &__gne_what,
                    )?;
                    __gne_vars.push(__gne_b + 4usize);
                    let __gne_b: usize = ::gne_core::__private::stage_base(
                        __gne_layout.g0_v0[((0) as usize)],
                        (k as isize),
                        6usize,
                        &__gne_what,
                    )?;
                    __gne_vars.push(__gne_b + 5usize);
                    let __gne_b: usize = ::gne_core::__private::stage_base(
                        __gne_layout.g0_v0[((1) as usize)],
                        (k as isize),
                        6usize,
                        &__gne_what,
                    )?;
                    __gne_vars.push(__gne_b + 4usize);
                    let __gne_b: usize = ::gne_core::__private::stage_base(
                        __gne_layout.g0_v0[((1) as usize)],
                        (k as isize),
                        6usize,
                        &__gne_what,
                    )?;
                    __gne_vars.push(__gne_b + 5usize);
                    __gne_elements
                        .push(::gne_core::game::ElementSpec {
                            kind: ::gne_core::game::ElementKind::Shared,
                            key: RacingGameKey::Shared0 { k },
                            vars: __gne_vars,
                            outputs: 1usize,
                            linear_vars: 0usize,
                            label: __gne_what(),
                            holders: ::gne_core::game::Holders::Readers,
                        });
                }
            }
            ::core::result::Result::Ok(::gne_core::game::GameStructure {
                players: __gne_layout.players(),
                blocks: __gne_layout.blocks(),
                lower,
                upper,
                elements: __gne_elements,
            })
        }
        fn shape(
            &self,
        ) -> ::core::result::Result<
            ::gne_core::game::GameShape,
            ::gne_core::game::GameError,
        > {
            ::core::result::Result::Ok(
                ::gne_core::game::GameShape::new().with("horizon", &self.horizon),
            )
        }
        fn bounds(
            &self,
            lower: &mut [f64],
            upper: &mut [f64],
        ) -> ::core::result::Result<(), ::gne_core::game::GameError> {
            let __gne_layout = __gne_layout(self)?;
            ::gne_core::__private::check_bounds_len(
                lower,
                upper,
                __gne_layout.num_vars,
            )?;
            __gne_write_bounds(
                self,
                &__gne_layout,
                &mut ::gne_core::__private::Bounds::new(
                    lower,
                    upper,
                    &__GNE_BOUND_SOURCES,
                ),
            )
        }
        fn eval_element(
            &self,
            key: &RacingGameKey,
            x_local: &[f64],
            order: ::gne_core::element::DerivativeOrder,
            out: &mut ::gne_core::element::ElementOutput,
        ) -> ::core::result::Result<(), ::gne_core::element::NonFiniteElement> {
            match *key {
                RacingGameKey::CarMinimize0 { i } => {
                    ::gne_core::element::evaluate(
                        &__ElemCarMinimize0 {
                            __gne_game: self,
                            i,
                        },
                        x_local,
                        order,
                        out,
                    )
                }
                RacingGameKey::CarMinimize1 { i, k } => {
                    ::gne_core::element::evaluate(
                        &__ElemCarMinimize1 {
                            __gne_game: self,
                            i,
                            k,
                        },
                        x_local,
                        order,
                        out,
                    )
                }
                RacingGameKey::CarSubjectTo0 { i, k } => {
                    ::gne_core::element::evaluate_split(
                        &__ElemCarSubjectTo0 {
                            __gne_game: self,
                            i,
                            k,
                        },
                        x_local,
                        order,
                        out,
                    )
                }
                RacingGameKey::Shared0 { k } => {
                    ::gne_core::element::evaluate(
                        &__ElemShared0 {
                            __gne_game: self,
                            k,
                        },
                        x_local,
                        order,
                        out,
                    )
                }
            }
        }
        fn parameters(&self) -> ::std::vec::Vec<::gne_core::game::ParameterInfo> {
            ::std::vec::Vec::from([
                ::gne_core::game::ParameterInfo {
                    name: "dt",
                    len: 1,
                    penalty_weight: false,
                    in_bounds: false,
                },
                ::gne_core::game::ParameterInfo {
                    name: "beta_u",
                    len: 1,
                    penalty_weight: false,
                    in_bounds: false,
                },
                ::gne_core::game::ParameterInfo {
                    name: "d_safe",
                    len: 1,
                    penalty_weight: false,
                    in_bounds: false,
                },
                ::gne_core::game::ParameterInfo {
                    name: "v_max",
                    len: self.v_max.len(),
                    penalty_weight: false,
                    in_bounds: true,
                },
                ::gne_core::game::ParameterInfo {
                    name: "half_width",
                    len: 1,
                    penalty_weight: false,
                    in_bounds: true,
                },
                ::gne_core::game::ParameterInfo {
                    name: "accel_limit",
                    len: 1,
                    penalty_weight: false,
                    in_bounds: true,
                },
                ::gne_core::game::ParameterInfo {
                    name: "steer_limit",
                    len: 1,
                    penalty_weight: false,
                    in_bounds: true,
                },
                ::gne_core::game::ParameterInfo {
                    name: "init",
                    len: self.init.as_flattened().len(),
                    penalty_weight: false,
                    in_bounds: true,
                },
            ])
        }
        fn parameter_value(
            &self,
            entry: ::gne_core::game::ParameterEntry,
        ) -> ::core::option::Option<f64> {
            match entry.field {
                0usize if entry.index == 0 => ::core::option::Option::Some(self.dt),
                1usize if entry.index == 0 => ::core::option::Option::Some(self.beta_u),
                2usize if entry.index == 0 => ::core::option::Option::Some(self.d_safe),
                3usize => self.v_max.get(entry.index).copied(),
                4usize if entry.index == 0 => {
                    ::core::option::Option::Some(self.half_width)
                }
                5usize if entry.index == 0 => {
                    ::core::option::Option::Some(self.accel_limit)
                }
                6usize if entry.index == 0 => {
                    ::core::option::Option::Some(self.steer_limit)
                }
                7usize => self.init.as_flattened().get(entry.index).copied(),
                _ => ::core::option::Option::None,
            }
        }
        fn set_parameter_value(
            &mut self,
            entry: ::gne_core::game::ParameterEntry,
            value: f64,
        ) -> bool {
            match entry.field {
                0usize if entry.index == 0 => {
                    self.dt = value;
                    true
                }
                1usize if entry.index == 0 => {
                    self.beta_u = value;
                    true
                }
                2usize if entry.index == 0 => {
                    self.d_safe = value;
                    true
                }
                3usize => {
                    match self.v_max.get_mut(entry.index) {
                        ::core::option::Option::Some(__gne_x) => {
                            *__gne_x = value;
                            true
                        }
                        ::core::option::Option::None => false,
                    }
                }
                4usize if entry.index == 0 => {
                    self.half_width = value;
                    true
                }
                5usize if entry.index == 0 => {
                    self.accel_limit = value;
                    true
                }
                6usize if entry.index == 0 => {
                    self.steer_limit = value;
                    true
                }
                7usize => {
                    match self.init.as_flattened_mut().get_mut(entry.index) {
                        ::core::option::Option::Some(__gne_x) => {
                            *__gne_x = value;
                            true
                        }
                        ::core::option::Option::None => false,
                    }
                }
                _ => false,
            }
        }
        fn eval_element_parameter(
            &self,
            key: &RacingGameKey,
            x_local: &[f64],
            entry: ::gne_core::game::ParameterEntry,
            out: &mut ::gne_core::element::ElementOutput,
        ) -> ::core::result::Result<
            ::gne_core::game::ParameterRead,
            ::gne_core::element::NonFiniteElement,
        > {
            match *key {
                RacingGameKey::CarMinimize0 { i } => {
                    ::core::result::Result::Ok(::gne_core::game::ParameterRead::NotRead)
                }
                RacingGameKey::CarMinimize1 { i, k } => {
                    if [1usize].contains(&entry.field) {
                        let __gne_e = __ElemCarMinimize1 {
                            __gne_game: self,
                            i,
                            k,
                        };
                        ::gne_core::parameter::evaluate_parameter::<
                            2usize,
                            1usize,
                        >(
                            &x_local[..2usize],
                            x_local.len(),
                            |__gne_v| __gne_e.eval_param(__gne_v, entry),
                            out,
                        )?;
                        return ::core::result::Result::Ok(
                            ::gne_core::game::ParameterRead::Read,
                        );
                    }
                    ::core::result::Result::Ok(::gne_core::game::ParameterRead::NotRead)
                }
                RacingGameKey::CarSubjectTo0 { i, k } => {
                    if [0usize].contains(&entry.field) {
                        return ::core::result::Result::Ok(
                            ::gne_core::game::ParameterRead::Opaque,
                        );
                    }
                    ::core::result::Result::Ok(::gne_core::game::ParameterRead::NotRead)
                }
                RacingGameKey::Shared0 { k } => {
                    if [2usize].contains(&entry.field) {
                        let __gne_e = __ElemShared0 {
                            __gne_game: self,
                            k,
                        };
                        ::gne_core::parameter::evaluate_parameter::<
                            4usize,
                            1usize,
                        >(
                            &x_local[..4usize],
                            x_local.len(),
                            |__gne_v| __gne_e.eval_param(__gne_v, entry),
                            out,
                        )?;
                        return ::core::result::Result::Ok(
                            ::gne_core::game::ParameterRead::Read,
                        );
                    }
                    ::core::result::Result::Ok(::gne_core::game::ParameterRead::NotRead)
                }
            }
        }
    }
    impl RacingGame {
        /// Indices of players `car[0]` to `car[1]` in the game's player list.
        pub const CAR: [usize; 2usize] = [0usize, 1usize];
        /// Number of players.
        pub const NUM_PLAYERS: usize = 2usize;
        /// The index of the player named `name` (as in
        /// `GameStructure::players`, e.g. `"car1"` or `"car[0]"`).
        pub fn player_index(name: &str) -> ::core::option::Option<usize> {
            match name {
                "car[0]" => ::core::option::Option::Some(0usize),
                "car[1]" => ::core::option::Option::Some(1usize),
                _ => ::core::option::Option::None,
            }
        }
        /// Reads a primal vector `x` (laid out as `structure()` says)
        /// player by player and variable by variable.
        ///
        /// # Errors
        /// `GameError::Structure` if `x` has the wrong length, and the
        /// errors of `structure()` for invalid parameters.
        pub fn profile(
            &self,
            x: &[f64],
        ) -> ::core::result::Result<RacingGameProfile, ::gne_core::game::GameError> {
            let __gne_layout = __gne_layout(self)?;
            if x.len() != __gne_layout.num_vars {
                return ::core::result::Result::Err(
                    ::gne_core::game::GameError::Structure(
                        ::std::format!(
                            "a primal vector of {} has {} entries, but {} were given",
                            "RacingGame", __gne_layout.num_vars, x.len()
                        ),
                    ),
                );
            }
            ::core::result::Result::Ok(RacingGameProfile {
                car: [
                    {
                        let __gne_p = 0usize;
                        RacingGameCarProfile {
                            x: ::gne_core::__private::read_staged::<
                                6usize,
                            >(x, __gne_layout.g0_v0[__gne_p]),
                            u: ::gne_core::__private::read_staged::<
                                2usize,
                            >(x, __gne_layout.g0_v1[__gne_p]),
                        }
                    },
                    {
                        let __gne_p = 1usize;
                        RacingGameCarProfile {
                            x: ::gne_core::__private::read_staged::<
                                6usize,
                            >(x, __gne_layout.g0_v0[__gne_p]),
                            u: ::gne_core::__private::read_staged::<
                                2usize,
                            >(x, __gne_layout.g0_v1[__gne_p]),
                        }
                    },
                ],
            })
        }
        /// Writes a profile into a primal vector: the inverse of
        /// [`Self::profile`] (useful for initial guesses).
        ///
        /// # Errors
        /// `GameError::Structure` if a staged variable has the wrong
        /// number of stages, and the errors of `structure()`.
        pub fn primal(
            &self,
            profile: &RacingGameProfile,
        ) -> ::core::result::Result<::std::vec::Vec<f64>, ::gne_core::game::GameError> {
            let __gne_layout = __gne_layout(self)?;
            let mut x = ::std::vec![0.0; __gne_layout.num_vars];
            for __gne_p in 0..2usize {
                let __gne_player = &profile.car[__gne_p];
                ::gne_core::__private::write_staged::<
                    6usize,
                >(
                    &mut x,
                    __gne_layout.g0_v0[__gne_p],
                    &__gne_player.x,
                    &::std::format!("{}[{}].{}", "car", __gne_p, "x"),
                )?;
                ::gne_core::__private::write_staged::<
                    2usize,
                >(
                    &mut x,
                    __gne_layout.g0_v1[__gne_p],
                    &__gne_player.u,
                    &::std::format!("{}[{}].{}", "car", __gne_p, "u"),
                )?;
            }
            ::core::result::Result::Ok(x)
        }
    }
    impl RacingGame {
        /// Reads the multipliers of `solution` (a solution of this game
        /// for its current shape) statement by statement.
        ///
        /// # Errors
        /// `GameError::Structure` if `solution` has another shape.
        pub fn multipliers(
            &self,
            solution: &::gne_core::game::GameSolution,
        ) -> ::core::result::Result<RacingGameMultipliers, ::gne_core::game::GameError> {
            let __gne_game = self;
            let mut __gne_m = <RacingGameMultipliers as ::core::default::Default>::default();
            let mut __gne_e: usize = 0;
            {
                for i in 0..2usize {
                    __gne_e += 1;
                }
            }
            {
                for i in 0..2usize {
                    let __gne_lo: usize = 0;
                    let __gne_hi: usize = __gne_game.horizon;
                    for k in __gne_lo..__gne_hi {
                        __gne_e += 1;
                    }
                }
            }
            {
                for i in 0..2usize {
                    let __gne_lo: usize = 0;
                    let __gne_hi: usize = __gne_game.horizon;
                    for k in __gne_lo..__gne_hi {
                        __gne_m
                            .car[i]
                            .subject_to_0
                            .push(
                                ::gne_core::__private::element_multipliers::<
                                    6usize,
                                >(solution, __gne_e)?,
                            );
                        __gne_e += 1;
                    }
                }
            }
            {
                let __gne_lo: usize = 1;
                let __gne_hi: usize = __gne_game.horizon;
                for k in __gne_lo..=__gne_hi {
                    __gne_m
                        .shared
                        .shared_0
                        .push(
                            ::gne_core::__private::element_multipliers::<
                                1,
                            >(solution, __gne_e)?[0],
                        );
                    __gne_e += 1;
                }
            }
            ::gne_core::__private::check_element_count(solution, __gne_e)?;
            ::core::result::Result::Ok(__gne_m)
        }
    }
    impl ::gne_core::game::TypedGame for RacingGame {
        type Profile = RacingGameProfile;
        type Multipliers = RacingGameMultipliers;
        fn profile(
            &self,
            x: &[f64],
        ) -> ::core::result::Result<RacingGameProfile, ::gne_core::game::GameError> {
            RacingGame::profile(self, x)
        }
        fn primal(
            &self,
            profile: &RacingGameProfile,
        ) -> ::core::result::Result<::std::vec::Vec<f64>, ::gne_core::game::GameError> {
            RacingGame::primal(self, profile)
        }
        fn multipliers(
            &self,
            solution: &::gne_core::game::GameSolution,
        ) -> ::core::result::Result<RacingGameMultipliers, ::gne_core::game::GameError> {
            RacingGame::multipliers(self, solution)
        }
    }
};
