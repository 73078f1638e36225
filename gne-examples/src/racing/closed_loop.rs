//! Closed-loop racing with game-solving cars: the controller factory that
//! plugs [`GameController`](super::GameController) into the simulator and the Monte Carlo study.

use std::sync::{Arc, Mutex, PoisonError};

use crate::sim::{CarController, ControllerError};
use crate::study::{ControllerFactory, ControllerRequest, EgoPolicy, StudyConfig, make_each};
use crate::track::TrackDescription;

use super::game::{DEFAULT_HORIZON, RacingGame};
use super::replay::Replays;
use super::{
    AdaptiveController, AdaptiveSettings, ControllerTemplate, paired_controllers, twin_controllers,
};

/// Makes a [`GameController`](super::GameController) per car and race: the car solves the racing
/// game of horizon `horizon` on the study's track with both cars' top
/// speeds, believing `alpha` as the request says; an ego of an
/// [`EgoPolicy::Adaptive`] scenario is an [`AdaptiveController`].
///
/// The game is compiled once per study configuration (track and speed
/// limits) and each controller copied from that [`ControllerTemplate`]:
/// when each race compiled its own, that was about 2% of `gne study`'s
/// instructions per race. A copy behaves exactly as a newly built
/// controller, so the results do not depend on which worker ran which
/// race. Two cars that believe the same `alpha` share one controller, two
/// that believe different values share the equilibria that solve both
/// cars' games ([`ControllerFactory::make_pair`]), and a controller that
/// comes to a period the way a controller of an earlier scenario of the
/// same race did replays that one's equilibrium (the request's
/// [`RaceScratch`](crate::study::RaceScratch) holds them; module
/// `racing::replay`).
#[derive(Debug, Clone)]
pub struct GameControllers {
    /// The game's horizon `N`.
    pub horizon: usize,
    /// How an adaptive ego moves its estimate.
    pub adaptive: AdaptiveSettings,
    templates: Templates,
}

impl GameControllers {
    /// Controllers with horizon `horizon` and the default adaptive settings.
    pub fn new(horizon: usize) -> Self {
        Self {
            horizon,
            ..Self::default()
        }
    }
}

impl Default for GameControllers {
    /// Horizon [`DEFAULT_HORIZON`].
    fn default() -> Self {
        Self {
            horizon: DEFAULT_HORIZON,
            adaptive: AdaptiveSettings::default(),
            templates: Templates::default(),
        }
    }
}

/// The compiled games met so far, by what a game is built from besides
/// the horizon (fixed per factory) and the initial state (a parameter).
#[derive(Default)]
struct Templates(Mutex<Vec<(GameKey, Arc<ControllerTemplate>)>>);

#[derive(PartialEq)]
struct GameKey {
    track: TrackDescription,
    v_max: [f64; 2],
}

impl Templates {
    /// The template for `config`'s game, compiled at the first request.
    fn get(
        &self,
        config: &StudyConfig,
        request: &ControllerRequest<'_>,
        horizon: usize,
    ) -> Result<Arc<ControllerTemplate>, ControllerError> {
        let key = GameKey {
            track: config.track.description().clone(),
            v_max: config.v_max,
        };
        // A worker that panicked left the list whole (a push is the only
        // change), so a poisoned lock is still usable.
        let mut list = self.0.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some((_, template)) = list.iter().find(|(k, _)| *k == key) {
            return Ok(Arc::clone(template));
        }
        let game = RacingGame::new(config.track.clone(), request.initial, config.v_max, horizon);
        let template = Arc::new(ControllerTemplate::new(game).map_err(ControllerError::new)?);
        list.push((key, Arc::clone(&template)));
        Ok(template)
    }
}

impl Clone for Templates {
    /// An empty list: a copy of the factory compiles its own games.
    fn clone(&self) -> Self {
        Self::default()
    }
}

impl std::fmt::Debug for Templates {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let compiled = self.0.lock().map_or(0, |list| list.len());
        f.debug_struct("Templates")
            .field("compiled", &compiled)
            .finish()
    }
}

impl ControllerFactory for GameControllers {
    fn make<'a>(
        &self,
        request: &ControllerRequest<'a>,
    ) -> Result<Box<dyn CarController + 'a>, ControllerError> {
        let config = request.config;
        let template = self.templates.get(config, request, self.horizon)?;
        let replays = request.scratch.get_or_insert_with(Replays::default);
        let controller = template
            .controller_replaying(request.car, request.alpha, &request.initial, replays)
            .map_err(ControllerError::new)?;
        let ego = request.car == config.race.ego;
        if ego && request.scenario.policy == EgoPolicy::Adaptive {
            let adaptive =
                AdaptiveController::new(controller, config.race.opponent(), self.adaptive)
                    .map_err(ControllerError::new)?;
            return Ok(Box::new(adaptive));
        }
        Ok(Box::new(controller))
    }

    /// Two cars that believe the same `alpha` (neither an adaptive ego)
    /// share one controller ([`twin_controllers`]): they would solve the
    /// same game from the same start every period. Two that believe
    /// different values share each period's first exact equilibrium where
    /// it solves the other's game too ([`paired_controllers`]).
    fn make_pair<'a>(
        &self,
        requests: [&ControllerRequest<'a>; 2],
    ) -> Result<[Box<dyn CarController + 'a>; 2], (usize, ControllerError)> {
        let adaptive = |r: &ControllerRequest<'_>| {
            r.car == r.config.race.ego && r.scenario.policy == EgoPolicy::Adaptive
        };
        let [first, second] = requests;
        let one_race = (first.car, second.car) == (0, 1)
            && std::ptr::eq(first.config, second.config)
            && first.initial == second.initial
            && !adaptive(first)
            && !adaptive(second);
        if !one_race {
            return make_each(self, requests);
        }
        let template = self
            .templates
            .get(first.config, first, self.horizon)
            .map_err(|e| (0, e))?;
        let replays = first.scratch.get_or_insert_with(Replays::default);
        let controller = |r: &ControllerRequest<'_>| {
            template
                .controller_replaying(r.car, r.alpha, &r.initial, Arc::clone(&replays))
                .map_err(|e| (r.car, ControllerError::new(e)))
        };
        if first.alpha.to_bits() == second.alpha.to_bits() {
            let twins = twin_controllers(controller(first)?);
            return Ok(twins.map(|c| Box::new(c) as Box<dyn CarController + 'a>));
        }
        let pair = paired_controllers([controller(first)?, controller(second)?]);
        Ok(pair.map(|c| Box::new(c) as Box<dyn CarController + 'a>))
    }
}
