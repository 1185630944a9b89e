//! Everything a dive's vehicle senses with: the structure as sound sees
//! it (built once), the navigation sensors (always carried) and the
//! imaging sonar (when the dive carries one), stepped together after
//! each sim step.

use std::sync::Arc;

use glam::DVec3;
use roview_sensors::{ParryAcousticScene, SonarImage};
use roview_sim::{Look, Sim};

use crate::navigation::{Navigation, NavigationRow};
use crate::sonar_feed::{SonarFeed, acoustic_world};

/// Depth of the USBL transceiver's head below sea level, m: on a pole
/// over the quay's edge, clear of the surface's bubbles.
const TRANSCEIVER_DEPTH_M: f64 = 1.0;

/// A dive's sensors.
pub struct DiveSensors {
    structure: Arc<ParryAcousticScene>,
    navigation: Navigation,
    sonar: Option<SonarFeed>,
    seed: u64,
}

impl DiveSensors {
    /// The sensors over the sim's structure, noise from the look's seed;
    /// the sonar only when `sonar`.
    pub fn new(sim: &Sim, look: &Look, sonar: bool) -> Self {
        let config = sim.config();
        // The transceiver hangs below where the cable leaves the quay (or,
        // without a cable, above the start).
        let topside_m = config
            .tether
            .as_ref()
            .map_or(config.start_position_m, |t| t.anchor_m);
        let transceiver_m = DVec3::new(topside_m.x, -TRANSCEIVER_DEPTH_M, topside_m.z);
        Self {
            structure: Arc::new(acoustic_world(sim, look)),
            navigation: Navigation::new(sim, transceiver_m, look.seed),
            sonar: sonar.then(|| SonarFeed::new(sim.dt_s(), look.seed, &config.vehicle.name)),
            seed: look.seed,
        }
    }

    /// After each step: reads what is due; the sonar when a new picture
    /// came.
    pub fn after_step(&mut self, sim: &Sim) -> Option<&SonarFeed> {
        self.navigation.after_step(sim, &self.structure);
        let sonar = self.sonar.as_mut()?;
        sonar.after_step(sim, &self.structure).then_some(&*sonar)
    }

    /// Pings the sonar now, fitting one if the dive carries none (a
    /// tool's one-off picture).
    pub fn ping_sonar(&mut self, sim: &Sim) -> &SonarImage {
        let seed = self.seed;
        self.sonar
            .get_or_insert_with(|| SonarFeed::new(sim.dt_s(), seed, &sim.config().vehicle.name))
            .ping(sim, &self.structure)
    }

    /// The sonar, when carried.
    pub fn sonar(&self) -> Option<&SonarFeed> {
        self.sonar.as_ref()
    }

    /// The sonar's controls, when carried.
    pub fn sonar_mut(&mut self) -> Option<&mut SonarFeed> {
        self.sonar.as_mut()
    }

    /// The navigation sensors.
    pub fn navigation(&self) -> &Navigation {
        &self.navigation
    }

    /// The navigation readings as telemetry columns at sim time `t_s`.
    pub fn row(&self, t_s: f64) -> NavigationRow {
        self.navigation.row(t_s)
    }

    /// The structure as sound sees it.
    pub fn structure(&self) -> &ParryAcousticScene {
        &self.structure
    }
}
