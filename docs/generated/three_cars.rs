// The expansion of the `game!` invocation in `gne-examples/src/games/three_cars.rs`,
// pretty-printed. Generated; do not edit. A test checks that it matches
// what the macro emits; regenerate with
//     GNE_BLESS=1 cargo test -p gne-tests --test generated_docs
//
// The game as written:
//
// game! {
//     /// The three-car game: one stage, `x_i = x0_i + v_i dt`, cars 2 and 3 in one lane.
//     pub struct ThreeCars {
//         params {
//             /// Initial positions of the three cars.
//             x0: [f64; 3],
//             /// Length of the single stage.
//             dt: f64,
//         }
//         player car1 {
//             var x;
//             var v;
//             minimize -x + car2.x + v * v / 2.0;
//             subject_to { x == x0[0] + v * dt; }
//         }
//         player car2 {
//             var x;
//             var v;
//             minimize -x + car1.x + v * v / 2.0;
//             subject_to { x == x0[1] + v * dt; }
//         }
//         player car3 {
//             var x;
//             var v;
//             minimize -car1.x + car2.x + v * v / 2.0;
//             subject_to { x == x0[2] + v * dt; }
//         }
//         shared {
//             car2.x <= car3.x;
//         }
//     }
// }

/// The three-car game: one stage, `x_i = x0_i + v_i dt`, cars 2 and 3 in one lane.
pub struct ThreeCars {
    /// Initial positions of the three cars.
    pub x0: [f64; 3],
    /// Length of the single stage.
    pub dt: f64,
}
/// Identifies one element (cost term or constraint) of [`ThreeCars`]: which statement, and the values of its player index and loop variables.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ThreeCarsKey {
    /// `car1.minimize[0]`: `-x + car2.x + v * v / 2.0`
    Car1Minimize0,
    /// `car1.subject_to[0]`: `x == x0[0] + v * dt`
    Car1SubjectTo0,
    /// `car2.minimize[0]`: `-x + car1.x + v * v / 2.0`
    Car2Minimize0,
    /// `car2.subject_to[0]`: `x == x0[1] + v * dt`
    Car2SubjectTo0,
    /// `car3.minimize[0]`: `-car1.x + car2.x + v * v / 2.0`
    Car3Minimize0,
    /// `car3.subject_to[0]`: `x == x0[2] + v * dt`
    Car3SubjectTo0,
    /// `shared[0]`: `car2.x <= car3.x`
    Shared0,
}
/// The decision variables of player `car1` of [`ThreeCars`].
#[derive(Debug, Clone, PartialEq)]
pub struct ThreeCarsCar1Profile {
    /// `x`.
    pub x: f64,
    /// `v`.
    pub v: f64,
}
/// The decision variables of player `car2` of [`ThreeCars`].
#[derive(Debug, Clone, PartialEq)]
pub struct ThreeCarsCar2Profile {
    /// `x`.
    pub x: f64,
    /// `v`.
    pub v: f64,
}
/// The decision variables of player `car3` of [`ThreeCars`].
#[derive(Debug, Clone, PartialEq)]
pub struct ThreeCarsCar3Profile {
    /// `x`.
    pub x: f64,
    /// `v`.
    pub v: f64,
}
/// A primal vector of [`ThreeCars`] read player by player (see `ThreeCars::profile`).
#[derive(Debug, Clone, PartialEq)]
pub struct ThreeCarsProfile {
    /// Player `car1`.
    pub car1: ThreeCarsCar1Profile,
    /// Player `car2`.
    pub car2: ThreeCarsCar2Profile,
    /// Player `car3`.
    pub car3: ThreeCarsCar3Profile,
}
/// The multipliers of player `car1`'s own constraints in [`ThreeCars`] (`mu` of equalities, `lambda >= 0` of inequalities).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ThreeCarsCar1Multipliers {
    /// `x == x0[0] + v * dt`: one entry per element (its loops in order; a statement split in cases, case by case), one multiplier each.
    pub subject_to_0: ::std::vec::Vec<f64>,
}
/// The multipliers of player `car2`'s own constraints in [`ThreeCars`] (`mu` of equalities, `lambda >= 0` of inequalities).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ThreeCarsCar2Multipliers {
    /// `x == x0[1] + v * dt`: one entry per element (its loops in order; a statement split in cases, case by case), one multiplier each.
    pub subject_to_0: ::std::vec::Vec<f64>,
}
/// The multipliers of player `car3`'s own constraints in [`ThreeCars`] (`mu` of equalities, `lambda >= 0` of inequalities).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ThreeCarsCar3Multipliers {
    /// `x == x0[2] + v * dt`: one entry per element (its loops in order; a statement split in cases, case by case), one multiplier each.
    pub subject_to_0: ::std::vec::Vec<f64>,
}
/// The fictitious multipliers `sigma >= 0` of the shared constraints of [`ThreeCars`]: player `i`'s own is `A_i sigma`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ThreeCarsSharedMultipliers {
    /// `car2.x <= car3.x`: one entry per element (its loops in order; a statement split in cases, case by case), one multiplier each.
    pub shared_0: ::std::vec::Vec<f64>,
}
/// The multipliers of a solution of [`ThreeCars`] (see `ThreeCars::multipliers`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ThreeCarsMultipliers {
    /// Player's own constraints.
    pub car1: ThreeCarsCar1Multipliers,
    /// Player's own constraints.
    pub car2: ThreeCarsCar2Multipliers,
    /// Player's own constraints.
    pub car3: ThreeCarsCar3Multipliers,
    /// The shared constraints.
    pub shared: ThreeCarsSharedMultipliers,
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
    static __GNE_BOUND_SOURCES: [(&str, &str); 0usize] = [];
    /// Offsets of every variable block for the current parameters.
    struct __GneLayout {
        num_vars: usize,
        g0_players: [(usize, usize); 1usize],
        g0_v0: [(usize, usize, usize); 1usize],
        g0_v1: [(usize, usize, usize); 1usize],
        g1_players: [(usize, usize); 1usize],
        g1_v0: [(usize, usize, usize); 1usize],
        g1_v1: [(usize, usize, usize); 1usize],
        g2_players: [(usize, usize); 1usize],
        g2_v0: [(usize, usize, usize); 1usize],
        g2_v1: [(usize, usize, usize); 1usize],
    }
    impl __GneLayout {
        fn players(&self) -> ::std::vec::Vec<::gne_core::game::PlayerLayout> {
            let mut players = ::std::vec::Vec::with_capacity(3usize);
            {
                let __gne_p = 0usize;
                let (start, end) = self.g0_players[__gne_p];
                players
                    .push(::gne_core::game::PlayerLayout {
                        name: ::std::format!("car1"),
                        vars: start..end,
                    });
            }
            {
                let __gne_p = 0usize;
                let (start, end) = self.g1_players[__gne_p];
                players
                    .push(::gne_core::game::PlayerLayout {
                        name: ::std::format!("car2"),
                        vars: start..end,
                    });
            }
            {
                let __gne_p = 0usize;
                let (start, end) = self.g2_players[__gne_p];
                players
                    .push(::gne_core::game::PlayerLayout {
                        name: ::std::format!("car3"),
                        vars: start..end,
                    });
            }
            players
        }
        fn blocks(&self) -> ::std::vec::Vec<::gne_core::game::VariableBlock> {
            let mut blocks = ::std::vec::Vec::new();
            {
                let __gne_p = 0usize;
                let (offset, first, end) = self.g0_v0[__gne_p];
                blocks
                    .push(::gne_core::game::VariableBlock {
                        player: 0usize + __gne_p,
                        name: ::std::string::String::from("x"),
                        offset,
                        dim: 1usize,
                        stages: first..end,
                    });
                let (offset, first, end) = self.g0_v1[__gne_p];
                blocks
                    .push(::gne_core::game::VariableBlock {
                        player: 0usize + __gne_p,
                        name: ::std::string::String::from("v"),
                        offset,
                        dim: 1usize,
                        stages: first..end,
                    });
            }
            {
                let __gne_p = 0usize;
                let (offset, first, end) = self.g1_v0[__gne_p];
                blocks
                    .push(::gne_core::game::VariableBlock {
                        player: 1usize + __gne_p,
                        name: ::std::string::String::from("x"),
                        offset,
                        dim: 1usize,
                        stages: first..end,
                    });
                let (offset, first, end) = self.g1_v1[__gne_p];
                blocks
                    .push(::gne_core::game::VariableBlock {
                        player: 1usize + __gne_p,
                        name: ::std::string::String::from("v"),
                        offset,
                        dim: 1usize,
                        stages: first..end,
                    });
            }
            {
                let __gne_p = 0usize;
                let (offset, first, end) = self.g2_v0[__gne_p];
                blocks
                    .push(::gne_core::game::VariableBlock {
                        player: 2usize + __gne_p,
                        name: ::std::string::String::from("x"),
                        offset,
                        dim: 1usize,
                        stages: first..end,
                    });
                let (offset, first, end) = self.g2_v1[__gne_p];
                blocks
                    .push(::gne_core::game::VariableBlock {
                        player: 2usize + __gne_p,
                        name: ::std::string::String::from("v"),
                        offset,
                        dim: 1usize,
                        stages: first..end,
                    });
            }
            blocks
        }
    }
    fn __gne_layout(
        __gne_game: &ThreeCars,
    ) -> ::core::result::Result<__GneLayout, ::gne_core::game::GameError> {
        let mut __gne_off: usize = 0;
        let mut g0_players = [(0usize, 0usize); 1usize];
        let mut g0_v0 = [(0usize, 0usize, 0usize); 1usize];
        let mut g0_v1 = [(0usize, 0usize, 0usize); 1usize];
        let mut g1_players = [(0usize, 0usize); 1usize];
        let mut g1_v0 = [(0usize, 0usize, 0usize); 1usize];
        let mut g1_v1 = [(0usize, 0usize, 0usize); 1usize];
        let mut g2_players = [(0usize, 0usize); 1usize];
        let mut g2_v0 = [(0usize, 0usize, 0usize); 1usize];
        let mut g2_v1 = [(0usize, 0usize, 0usize); 1usize];
        {
            let __gne_p = 0usize;
            let __gne_first = __gne_off;
            g0_v0[__gne_p] = ::gne_core::__private::block(&mut __gne_off, 0, 1, 1usize)?;
            g0_v1[__gne_p] = ::gne_core::__private::block(&mut __gne_off, 0, 1, 1usize)?;
            g0_players[__gne_p] = (__gne_first, __gne_off);
        }
        {
            let __gne_p = 0usize;
            let __gne_first = __gne_off;
            g1_v0[__gne_p] = ::gne_core::__private::block(&mut __gne_off, 0, 1, 1usize)?;
            g1_v1[__gne_p] = ::gne_core::__private::block(&mut __gne_off, 0, 1, 1usize)?;
            g1_players[__gne_p] = (__gne_first, __gne_off);
        }
        {
            let __gne_p = 0usize;
            let __gne_first = __gne_off;
            g2_v0[__gne_p] = ::gne_core::__private::block(&mut __gne_off, 0, 1, 1usize)?;
            g2_v1[__gne_p] = ::gne_core::__private::block(&mut __gne_off, 0, 1, 1usize)?;
            g2_players[__gne_p] = (__gne_first, __gne_off);
        }
        ::core::result::Result::Ok(__GneLayout {
            num_vars: __gne_off,
            g0_players,
            g0_v0,
            g0_v1,
            g1_players,
            g1_v0,
            g1_v1,
            g2_players,
            g2_v0,
            g2_v1,
        })
    }
    /// `-x + car2.x + v * v / 2.0`
    struct __ElemCar1Minimize0<'a> {
        __gne_game: &'a ThreeCars,
    }
    impl ::gne_core::element::ElementFn<3usize, 1usize> for __ElemCar1Minimize0<'_> {
        #[inline]
        fn eval<D: ::gne_core::num_dual::DualNum<Primitive = f64> + Copy>(
            &self,
            __gne_v: &[D; 3usize],
        ) -> [D; 1usize] {
            let __gne_game: &ThreeCars = self.__gne_game;
            let __gne_s0: D = __gne_v[0usize];
            let __gne_s1: D = __gne_v[1usize];
            let __gne_s2: D = __gne_v[2usize];
            [-__gne_s0 + __gne_s1 + __gne_s2 * __gne_s2 / 2.0]
        }
    }
    /// `x == x0[0] + v * dt`
    struct __ElemCar1SubjectTo0<'a> {
        __gne_game: &'a ThreeCars,
    }
    impl ::gne_core::element::SplitElementFn<1usize, 1usize, 1usize>
    for __ElemCar1SubjectTo0<'_> {
        #[inline]
        fn eval_nonlinear<D: ::gne_core::num_dual::DualNum<Primitive = f64> + Copy>(
            &self,
            __gne_v: &[D; 1usize],
        ) -> [D; 1usize] {
            let __gne_game: &ThreeCars = self.__gne_game;
            let __gne_s1: D = __gne_v[0usize];
            [-(__gne_s1 * __gne_game.dt + __gne_game.x0[0])]
        }
        fn linear_coefficients(&self) -> [[f64; 1usize]; 1usize] {
            ::core::array::from_fn(|__gne_c| {
                ::core::array::from_fn(|__gne_j| {
                    if __gne_c == __gne_j { 1.0 } else { 0.0 }
                })
            })
        }
    }
    impl __ElemCar1SubjectTo0<'_> {
        #[inline]
        fn eval_param(
            &self,
            __gne_v: &[::gne_core::parameter::ParamDual<1usize>; 1usize],
            __gne_entry: ::gne_core::game::ParameterEntry,
        ) -> [::gne_core::parameter::ParamDual<1usize>; 1usize] {
            use ::gne_core::num_dual::DualNum as _;
            type D = ::gne_core::parameter::ParamDual<1usize>;
            let __gne_game: &ThreeCars = self.__gne_game;
            let __gne_s1: D = __gne_v[0usize];
            let __gne_p_x0 = ::gne_core::parameter::array::<
                1usize,
                _,
            >(&__gne_game.x0, 0usize, __gne_entry);
            let __gne_p_dt = ::gne_core::parameter::scalar::<
                1usize,
            >(__gne_game.dt, 1usize, __gne_entry);
            [-(__gne_s1 * __gne_p_dt + __gne_p_x0[0])]
        }
    }
    /// `-x + car1.x + v * v / 2.0`
    struct __ElemCar2Minimize0<'a> {
        __gne_game: &'a ThreeCars,
    }
    impl ::gne_core::element::ElementFn<3usize, 1usize> for __ElemCar2Minimize0<'_> {
        #[inline]
        fn eval<D: ::gne_core::num_dual::DualNum<Primitive = f64> + Copy>(
            &self,
            __gne_v: &[D; 3usize],
        ) -> [D; 1usize] {
            let __gne_game: &ThreeCars = self.__gne_game;
            let __gne_s0: D = __gne_v[0usize];
            let __gne_s1: D = __gne_v[1usize];
            let __gne_s2: D = __gne_v[2usize];
            [-__gne_s0 + __gne_s1 + __gne_s2 * __gne_s2 / 2.0]
        }
    }
    /// `x == x0[1] + v * dt`
    struct __ElemCar2SubjectTo0<'a> {
        __gne_game: &'a ThreeCars,
    }
    impl ::gne_core::element::SplitElementFn<1usize, 1usize, 1usize>
    for __ElemCar2SubjectTo0<'_> {
        #[inline]
        fn eval_nonlinear<D: ::gne_core::num_dual::DualNum<Primitive = f64> + Copy>(
            &self,
            __gne_v: &[D; 1usize],
        ) -> [D; 1usize] {
            let __gne_game: &ThreeCars = self.__gne_game;
            let __gne_s1: D = __gne_v[0usize];
            [-(__gne_s1 * __gne_game.dt + __gne_game.x0[1])]
        }
        fn linear_coefficients(&self) -> [[f64; 1usize]; 1usize] {
            ::core::array::from_fn(|__gne_c| {
                ::core::array::from_fn(|__gne_j| {
                    if __gne_c == __gne_j { 1.0 } else { 0.0 }
                })
            })
        }
    }
    impl __ElemCar2SubjectTo0<'_> {
        #[inline]
        fn eval_param(
            &self,
            __gne_v: &[::gne_core::parameter::ParamDual<1usize>; 1usize],
            __gne_entry: ::gne_core::game::ParameterEntry,
        ) -> [::gne_core::parameter::ParamDual<1usize>; 1usize] {
            use ::gne_core::num_dual::DualNum as _;
            type D = ::gne_core::parameter::ParamDual<1usize>;
            let __gne_game: &ThreeCars = self.__gne_game;
            let __gne_s1: D = __gne_v[0usize];
            let __gne_p_x0 = ::gne_core::parameter::array::<
                1usize,
                _,
            >(&__gne_game.x0, 0usize, __gne_entry);
            let __gne_p_dt = ::gne_core::parameter::scalar::<
                1usize,
            >(__gne_game.dt, 1usize, __gne_entry);
            [-(__gne_s1 * __gne_p_dt + __gne_p_x0[1])]
        }
    }
    /// `-car1.x + car2.x + v * v / 2.0`
    struct __ElemCar3Minimize0<'a> {
        __gne_game: &'a ThreeCars,
    }
    impl ::gne_core::element::ElementFn<3usize, 1usize> for __ElemCar3Minimize0<'_> {
        #[inline]
        fn eval<D: ::gne_core::num_dual::DualNum<Primitive = f64> + Copy>(
            &self,
            __gne_v: &[D; 3usize],
        ) -> [D; 1usize] {
            let __gne_game: &ThreeCars = self.__gne_game;
            let __gne_s0: D = __gne_v[0usize];
            let __gne_s1: D = __gne_v[1usize];
            let __gne_s2: D = __gne_v[2usize];
            [-__gne_s0 + __gne_s1 + __gne_s2 * __gne_s2 / 2.0]
        }
    }
    /// `x == x0[2] + v * dt`
    struct __ElemCar3SubjectTo0<'a> {
        __gne_game: &'a ThreeCars,
    }
    impl ::gne_core::element::SplitElementFn<1usize, 1usize, 1usize>
    for __ElemCar3SubjectTo0<'_> {
        #[inline]
        fn eval_nonlinear<D: ::gne_core::num_dual::DualNum<Primitive = f64> + Copy>(
            &self,
            __gne_v: &[D; 1usize],
        ) -> [D; 1usize] {
            let __gne_game: &ThreeCars = self.__gne_game;
            let __gne_s1: D = __gne_v[0usize];
            [-(__gne_s1 * __gne_game.dt + __gne_game.x0[2])]
        }
        fn linear_coefficients(&self) -> [[f64; 1usize]; 1usize] {
            ::core::array::from_fn(|__gne_c| {
                ::core::array::from_fn(|__gne_j| {
                    if __gne_c == __gne_j { 1.0 } else { 0.0 }
                })
            })
        }
    }
    impl __ElemCar3SubjectTo0<'_> {
        #[inline]
        fn eval_param(
            &self,
            __gne_v: &[::gne_core::parameter::ParamDual<1usize>; 1usize],
            __gne_entry: ::gne_core::game::ParameterEntry,
        ) -> [::gne_core::parameter::ParamDual<1usize>; 1usize] {
            use ::gne_core::num_dual::DualNum as _;
            type D = ::gne_core::parameter::ParamDual<1usize>;
            let __gne_game: &ThreeCars = self.__gne_game;
            let __gne_s1: D = __gne_v[0usize];
            let __gne_p_x0 = ::gne_core::parameter::array::<
                1usize,
                _,
            >(&__gne_game.x0, 0usize, __gne_entry);
            let __gne_p_dt = ::gne_core::parameter::scalar::<
                1usize,
            >(__gne_game.dt, 1usize, __gne_entry);
            [-(__gne_s1 * __gne_p_dt + __gne_p_x0[2])]
        }
    }
    /// `car2.x <= car3.x`
    struct __ElemShared0<'a> {
        __gne_game: &'a ThreeCars,
    }
    impl ::gne_core::element::SplitElementFn<1usize, 1usize, 1usize>
    for __ElemShared0<'_> {
        #[inline]
        fn eval_nonlinear<D: ::gne_core::num_dual::DualNum<Primitive = f64> + Copy>(
            &self,
            __gne_v: &[D; 1usize],
        ) -> [D; 1usize] {
            let __gne_game: &ThreeCars = self.__gne_game;
            let __gne_s1: D = __gne_v[0usize];
            [-__gne_s1]
        }
        fn linear_coefficients(&self) -> [[f64; 1usize]; 1usize] {
            ::core::array::from_fn(|__gne_c| {
                ::core::array::from_fn(|__gne_j| {
                    if __gne_c == __gne_j { 1.0 } else { 0.0 }
                })
            })
        }
    }
    /// Evaluates every simple bound statement into `__gne_bounds`.
    fn __gne_write_bounds(
        __gne_game: &ThreeCars,
        __gne_layout: &__GneLayout,
        __gne_bounds: &mut ::gne_core::__private::Bounds<'_>,
    ) -> ::core::result::Result<(), ::gne_core::game::GameError> {
        ::core::result::Result::Ok(())
    }
    impl ::gne_core::game::Game for ThreeCars {
        type Key = ThreeCarsKey;
        fn structure(
            &self,
        ) -> ::core::result::Result<
            ::gne_core::game::GameStructure<ThreeCarsKey>,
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
            let mut __gne_elements = ::std::vec::Vec::with_capacity(7usize);
            {
                let __gne_what = || ::std::format!("car1.minimize[0]");
                let mut __gne_vars = ::std::vec::Vec::with_capacity(3usize);
                __gne_vars.push(__gne_layout.g0_v0[0usize].0);
                __gne_vars.push(__gne_layout.g1_v0[0usize].0);
                __gne_vars.push(__gne_layout.g0_v1[0usize].0);
                __gne_elements
                    .push(::gne_core::game::ElementSpec {
                        kind: ::gne_core::game::ElementKind::Cost {
                            player: 0usize,
                        },
                        key: ThreeCarsKey::Car1Minimize0,
                        vars: __gne_vars,
                        outputs: 1usize,
                        linear_vars: 0usize,
                        label: __gne_what(),
                        holders: ::gne_core::game::Holders::Readers,
                    });
            }
            {
                let __gne_what = || ::std::format!("car1.subject_to[0]");
                let mut __gne_vars = ::std::vec::Vec::with_capacity(2usize);
                __gne_vars.push(__gne_layout.g0_v1[0usize].0);
                __gne_vars.push(__gne_layout.g0_v0[0usize].0);
                __gne_elements
                    .push(::gne_core::game::ElementSpec {
                        kind: ::gne_core::game::ElementKind::Equality {
                            player: 0usize,
                        },
                        key: ThreeCarsKey::Car1SubjectTo0,
                        vars: __gne_vars,
                        outputs: 1usize,
                        linear_vars: 1usize,
                        label: __gne_what(),
                        holders: ::gne_core::game::Holders::Readers,
                    });
            }
            {
                let __gne_what = || ::std::format!("car2.minimize[0]");
                let mut __gne_vars = ::std::vec::Vec::with_capacity(3usize);
                __gne_vars.push(__gne_layout.g1_v0[0usize].0);
                __gne_vars.push(__gne_layout.g0_v0[0usize].0);
                __gne_vars.push(__gne_layout.g1_v1[0usize].0);
                __gne_elements
                    .push(::gne_core::game::ElementSpec {
                        kind: ::gne_core::game::ElementKind::Cost {
                            player: 1usize,
                        },
                        key: ThreeCarsKey::Car2Minimize0,
                        vars: __gne_vars,
                        outputs: 1usize,
                        linear_vars: 0usize,
                        label: __gne_what(),
                        holders: ::gne_core::game::Holders::Readers,
                    });
            }
            {
                let __gne_what = || ::std::format!("car2.subject_to[0]");
                let mut __gne_vars = ::std::vec::Vec::with_capacity(2usize);
                __gne_vars.push(__gne_layout.g1_v1[0usize].0);
                __gne_vars.push(__gne_layout.g1_v0[0usize].0);
                __gne_elements
                    .push(::gne_core::game::ElementSpec {
                        kind: ::gne_core::game::ElementKind::Equality {
                            player: 1usize,
                        },
                        key: ThreeCarsKey::Car2SubjectTo0,
                        vars: __gne_vars,
                        outputs: 1usize,
                        linear_vars: 1usize,
                        label: __gne_what(),
                        holders: ::gne_core::game::Holders::Readers,
                    });
            }
            {
                let __gne_what = || ::std::format!("car3.minimize[0]");
                let mut __gne_vars = ::std::vec::Vec::with_capacity(3usize);
                __gne_vars.push(__gne_layout.g0_v0[0usize].0);
                __gne_vars.push(__gne_layout.g1_v0[0usize].0);
                __gne_vars.push(__gne_layout.g2_v1[0usize].0);
                __gne_elements
                    .push(::gne_core::game::ElementSpec {
                        kind: ::gne_core::game::ElementKind::Cost {
                            player: 2usize,
                        },
                        key: ThreeCarsKey::Car3Minimize0,
                        vars: __gne_vars,
                        outputs: 1usize,
                        linear_vars: 0usize,
                        label: __gne_what(),
                        holders: ::gne_core::game::Holders::Readers,
                    });
            }
            {
                let __gne_what = || ::std::format!("car3.subject_to[0]");
                let mut __gne_vars = ::std::vec::Vec::with_capacity(2usize);
                __gne_vars.push(__gne_layout.g2_v1[0usize].0);
                __gne_vars.push(__gne_layout.g2_v0[0usize].0);
                __gne_elements
                    .push(::gne_core::game::ElementSpec {
                        kind: ::gne_core::game::ElementKind::Equality {
                            player: 2usize,
                        },
                        key: ThreeCarsKey::Car3SubjectTo0,
                        vars: __gne_vars,
                        outputs: 1usize,
                        linear_vars: 1usize,
                        label: __gne_what(),
                        holders: ::gne_core::game::Holders::Readers,
                    });
            }
            {
                let __gne_what = || ::std::format!("shared[0]");
                let mut __gne_vars = ::std::vec::Vec::with_capacity(2usize);
                __gne_vars.push(__gne_layout.g2_v0[0usize].0);
                __gne_vars.push(__gne_layout.g1_v0[0usize].0);
                __gne_elements
                    .push(::gne_core::game::ElementSpec {
                        kind: ::gne_core::game::ElementKind::Shared,
                        key: ThreeCarsKey::Shared0,
                        vars: __gne_vars,
                        outputs: 1usize,
                        linear_vars: 1usize,
                        label: __gne_what(),
                        holders: ::gne_core::game::Holders::Readers,
                    });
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
            ::core::result::Result::Ok(::gne_core::game::GameShape::new())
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
            key: &ThreeCarsKey,
            x_local: &[f64],
            order: ::gne_core::element::DerivativeOrder,
            out: &mut ::gne_core::element::ElementOutput,
        ) -> ::core::result::Result<(), ::gne_core::element::NonFiniteElement> {
            match *key {
                ThreeCarsKey::Car1Minimize0 => {
                    ::gne_core::element::evaluate(
                        &__ElemCar1Minimize0 {
                            __gne_game: self,
                        },
                        x_local,
                        order,
                        out,
                    )
                }
                ThreeCarsKey::Car1SubjectTo0 => {
                    ::gne_core::element::evaluate_split(
                        &__ElemCar1SubjectTo0 {
                            __gne_game: self,
                        },
                        x_local,
                        order,
                        out,
                    )
                }
                ThreeCarsKey::Car2Minimize0 => {
                    ::gne_core::element::evaluate(
                        &__ElemCar2Minimize0 {
                            __gne_game: self,
                        },
                        x_local,
                        order,
                        out,
                    )
                }
                ThreeCarsKey::Car2SubjectTo0 => {
                    ::gne_core::element::evaluate_split(
                        &__ElemCar2SubjectTo0 {
                            __gne_game: self,
                        },
                        x_local,
                        order,
                        out,
                    )
                }
                ThreeCarsKey::Car3Minimize0 => {
                    ::gne_core::element::evaluate(
                        &__ElemCar3Minimize0 {
                            __gne_game: self,
                        },
                        x_local,
                        order,
                        out,
                    )
                }
                ThreeCarsKey::Car3SubjectTo0 => {
                    ::gne_core::element::evaluate_split(
                        &__ElemCar3SubjectTo0 {
                            __gne_game: self,
                        },
                        x_local,
                        order,
                        out,
                    )
                }
                ThreeCarsKey::Shared0 => {
                    ::gne_core::element::evaluate_split(
                        &__ElemShared0 { __gne_game: self },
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
                    name: "x0",
                    len: self.x0.len(),
                    penalty_weight: false,
                    in_bounds: false,
                },
                ::gne_core::game::ParameterInfo {
                    name: "dt",
                    len: 1,
                    penalty_weight: false,
                    in_bounds: false,
                },
            ])
        }
        fn parameter_value(
            &self,
            entry: ::gne_core::game::ParameterEntry,
        ) -> ::core::option::Option<f64> {
            match entry.field {
                0usize => self.x0.get(entry.index).copied(),
                1usize if entry.index == 0 => ::core::option::Option::Some(self.dt),
                _ => ::core::option::Option::None,
            }
        }
        fn set_parameter_value(
            &mut self,
            entry: ::gne_core::game::ParameterEntry,
            value: f64,
        ) -> bool {
            match entry.field {
                0usize => {
                    match self.x0.get_mut(entry.index) {
                        ::core::option::Option::Some(__gne_x) => {
                            *__gne_x = value;
                            true
                        }
                        ::core::option::Option::None => false,
                    }
                }
                1usize if entry.index == 0 => {
                    self.dt = value;
                    true
                }
                _ => false,
            }
        }
        fn eval_element_parameter(
            &self,
            key: &ThreeCarsKey,
            x_local: &[f64],
            entry: ::gne_core::game::ParameterEntry,
            out: &mut ::gne_core::element::ElementOutput,
        ) -> ::core::result::Result<
            ::gne_core::game::ParameterRead,
            ::gne_core::element::NonFiniteElement,
        > {
            match *key {
                ThreeCarsKey::Car1Minimize0 => {
                    ::core::result::Result::Ok(::gne_core::game::ParameterRead::NotRead)
                }
                ThreeCarsKey::Car1SubjectTo0 => {
                    if [0usize, 1usize].contains(&entry.field) {
                        let __gne_e = __ElemCar1SubjectTo0 {
                            __gne_game: self,
                        };
                        ::gne_core::parameter::evaluate_parameter::<
                            1usize,
                            1usize,
                        >(
                            &x_local[..1usize],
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
                ThreeCarsKey::Car2Minimize0 => {
                    ::core::result::Result::Ok(::gne_core::game::ParameterRead::NotRead)
                }
                ThreeCarsKey::Car2SubjectTo0 => {
                    if [0usize, 1usize].contains(&entry.field) {
                        let __gne_e = __ElemCar2SubjectTo0 {
                            __gne_game: self,
                        };
                        ::gne_core::parameter::evaluate_parameter::<
                            1usize,
                            1usize,
                        >(
                            &x_local[..1usize],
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
                ThreeCarsKey::Car3Minimize0 => {
                    ::core::result::Result::Ok(::gne_core::game::ParameterRead::NotRead)
                }
                ThreeCarsKey::Car3SubjectTo0 => {
                    if [0usize, 1usize].contains(&entry.field) {
                        let __gne_e = __ElemCar3SubjectTo0 {
                            __gne_game: self,
                        };
                        ::gne_core::parameter::evaluate_parameter::<
                            1usize,
                            1usize,
                        >(
                            &x_local[..1usize],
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
                ThreeCarsKey::Shared0 => {
                    ::core::result::Result::Ok(::gne_core::game::ParameterRead::NotRead)
                }
            }
        }
    }
    impl ThreeCars {
        /// Index of player `car1` in the game's player list.
        pub const CAR1: usize = 0usize;
        /// Index of player `car2` in the game's player list.
        pub const CAR2: usize = 1usize;
        /// Index of player `car3` in the game's player list.
        pub const CAR3: usize = 2usize;
        /// Number of players.
        pub const NUM_PLAYERS: usize = 3usize;
        /// The index of the player named `name` (as in
        /// `GameStructure::players`, e.g. `"car1"` or `"car[0]"`).
        pub fn player_index(name: &str) -> ::core::option::Option<usize> {
            match name {
                "car1" => ::core::option::Option::Some(0usize),
                "car2" => ::core::option::Option::Some(1usize),
                "car3" => ::core::option::Option::Some(2usize),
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
        ) -> ::core::result::Result<ThreeCarsProfile, ::gne_core::game::GameError> {
            let __gne_layout = __gne_layout(self)?;
            if x.len() != __gne_layout.num_vars {
                return ::core::result::Result::Err(
                    ::gne_core::game::GameError::Structure(
                        ::std::format!(
                            "a primal vector of {} has {} entries, but {} were given",
                            "ThreeCars", __gne_layout.num_vars, x.len()
                        ),
                    ),
                );
            }
            ::core::result::Result::Ok(ThreeCarsProfile {
                car1: {
                    let __gne_p = 0usize;
                    ThreeCarsCar1Profile {
                        x: x[__gne_layout.g0_v0[__gne_p].0],
                        v: x[__gne_layout.g0_v1[__gne_p].0],
                    }
                },
                car2: {
                    let __gne_p = 0usize;
                    ThreeCarsCar2Profile {
                        x: x[__gne_layout.g1_v0[__gne_p].0],
                        v: x[__gne_layout.g1_v1[__gne_p].0],
                    }
                },
                car3: {
                    let __gne_p = 0usize;
                    ThreeCarsCar3Profile {
                        x: x[__gne_layout.g2_v0[__gne_p].0],
                        v: x[__gne_layout.g2_v1[__gne_p].0],
                    }
                },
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
            profile: &ThreeCarsProfile,
        ) -> ::core::result::Result<::std::vec::Vec<f64>, ::gne_core::game::GameError> {
            let __gne_layout = __gne_layout(self)?;
            let mut x = ::std::vec![0.0; __gne_layout.num_vars];
            {
                let __gne_p = 0usize;
                let __gne_player = &profile.car1;
                x[__gne_layout.g0_v0[__gne_p].0] = __gne_player.x;
                x[__gne_layout.g0_v1[__gne_p].0] = __gne_player.v;
            }
            {
                let __gne_p = 0usize;
                let __gne_player = &profile.car2;
                x[__gne_layout.g1_v0[__gne_p].0] = __gne_player.x;
                x[__gne_layout.g1_v1[__gne_p].0] = __gne_player.v;
            }
            {
                let __gne_p = 0usize;
                let __gne_player = &profile.car3;
                x[__gne_layout.g2_v0[__gne_p].0] = __gne_player.x;
                x[__gne_layout.g2_v1[__gne_p].0] = __gne_player.v;
            }
            ::core::result::Result::Ok(x)
        }
    }
    impl ThreeCars {
        /// Reads the multipliers of `solution` (a solution of this game
        /// for its current shape) statement by statement.
        ///
        /// # Errors
        /// `GameError::Structure` if `solution` has another shape.
        pub fn multipliers(
            &self,
            solution: &::gne_core::game::GameSolution,
        ) -> ::core::result::Result<ThreeCarsMultipliers, ::gne_core::game::GameError> {
            let __gne_game = self;
            let mut __gne_m = <ThreeCarsMultipliers as ::core::default::Default>::default();
            let mut __gne_e: usize = 0;
            {
                __gne_e += 1;
            }
            {
                __gne_m
                    .car1
                    .subject_to_0
                    .push(
                        ::gne_core::__private::element_multipliers::<
                            1,
                        >(solution, __gne_e)?[0],
                    );
                __gne_e += 1;
            }
            {
                __gne_e += 1;
            }
            {
                __gne_m
                    .car2
                    .subject_to_0
                    .push(
                        ::gne_core::__private::element_multipliers::<
                            1,
                        >(solution, __gne_e)?[0],
                    );
                __gne_e += 1;
            }
            {
                __gne_e += 1;
            }
            {
                __gne_m
                    .car3
                    .subject_to_0
                    .push(
                        ::gne_core::__private::element_multipliers::<
                            1,
                        >(solution, __gne_e)?[0],
                    );
                __gne_e += 1;
            }
            {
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
            ::gne_core::__private::check_element_count(solution, __gne_e)?;
            ::core::result::Result::Ok(__gne_m)
        }
    }
    impl ::gne_core::game::TypedGame for ThreeCars {
        type Profile = ThreeCarsProfile;
        type Multipliers = ThreeCarsMultipliers;
        fn profile(
            &self,
            x: &[f64],
        ) -> ::core::result::Result<ThreeCarsProfile, ::gne_core::game::GameError> {
            ThreeCars::profile(self, x)
        }
        fn primal(
            &self,
            profile: &ThreeCarsProfile,
        ) -> ::core::result::Result<::std::vec::Vec<f64>, ::gne_core::game::GameError> {
            ThreeCars::primal(self, profile)
        }
        fn multipliers(
            &self,
            solution: &::gne_core::game::GameSolution,
        ) -> ::core::result::Result<ThreeCarsMultipliers, ::gne_core::game::GameError> {
            ThreeCars::multipliers(self, solution)
        }
    }
};
