//! The ROV umbilical: an XPBD cable (Macklin et al. 2016, 2019) from a
//! topside anchor to the vehicle, with a finite reel, a hard reach limit
//! measured by string-pulling the taut route, and snag detection.
//!
//! May depend on parry3d (collision against the world's shapes), glam and
//! serde. It knows nothing of rapier, the vehicle model or the renderer:
//! the sim hands it the vehicle's position, the obstacles and the water.
//!
//! ```
//! use glam::Vec3;
//! use roview_tether::{Obstacles, Reel, StillWater, Tether, TetherParameters, TetherState};
//!
//! let mut tether = Tether::new(TetherParameters::default(), Vec3::ZERO, Vec3::new(0.0, -5.0, 10.0)).unwrap();
//! tether.step(1.0 / 240.0, Vec3::new(0.0, -5.0, 10.01), Reel::Hold, &Obstacles::new(), &StillWater);
//! assert_eq!(tether.state(), TetherState::Slack);
//! assert_eq!(tether.probes(), 1, "open water costs one probe");
//! ```

pub mod obstacles;
pub mod tether;
pub mod tether_parameters;

pub use obstacles::{Obstacle, Obstacles, SegmentContact};
pub use tether::{Reel, StillWater, Tether, TetherState, UniformCurrent, Water};
pub use tether_parameters::TetherParameters;
