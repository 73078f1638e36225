//! Closed-loop racing with game-solving cars: the controller factory that
//! plugs [`GameController`] into the simulator and the Monte Carlo study.

use crate::sim::{CarController, ControllerError};
use crate::study::{ControllerFactory, ControllerRequest};

use super::GameController;
use super::game::{DEFAULT_HORIZON, RacingGame};

/// Makes a [`GameController`] per car and race: the car solves the racing
/// game of horizon `horizon` on the study's track with both cars' top
/// speeds, believing `alpha` as the request says.
#[derive(Debug, Clone, Copy)]
pub struct GameControllers {
    /// The game's horizon `N`.
    pub horizon: usize,
}

impl Default for GameControllers {
    /// Horizon [`DEFAULT_HORIZON`].
    fn default() -> Self {
        Self {
            horizon: DEFAULT_HORIZON,
        }
    }
}

impl ControllerFactory for GameControllers {
    fn make<'a>(
        &self,
        request: &ControllerRequest<'a>,
    ) -> Result<Box<dyn CarController + 'a>, ControllerError> {
        let config = request.config;
        let game = RacingGame::new(
            config.track.clone(),
            request.initial,
            config.v_max,
            self.horizon,
        );
        let controller =
            GameController::new(game, request.car, request.alpha).map_err(ControllerError::new)?;
        Ok(Box::new(controller))
    }
}
