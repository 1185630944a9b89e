//! The forward-looking multibeam imaging sonar: a ray model in the manner
//! of OceanSim's imaging sonar (per hit R·cos θ·loss, binned in range and
//! azimuth) with fully developed speckle as in Choi et al. 2021
//! ("Physics-based modelling and simulation of multibeam echosounder
//! perception for autonomous underwater manipulation", Front. Robot. AI
//! 8:706646: Gaussian real and imaginary parts per scatterer).
//!
//! Per beam, `rays_per_beam` rays cross the vertical field at its centre
//! azimuth. Each ray's first hit (so structure casts acoustic shadows)
//! returns `R · cos(θ)ᵖ · (1 m/r)ⁿ · 10^(−2αr/10) / K` spread over the
//! range its angular footprint covers on the surface: to first order a
//! plane with normal n seen along d spans r·(δθ·|n·e_θ| + δφ·|n·e_φ|)/|n·d|
//! in range, e_θ and e_φ being the beam's azimuth and elevation
//! directions. Each bin's echo S and the receiver noise N add as complex
//! Gaussian fields, so its intensity is (S + N)·E with E unit-mean
//! exponential (Rayleigh amplitude), then multiplied by the gain.

use glam::{DQuat, DVec3, Quat, Vec3};
use serde::{Deserialize, Serialize};

use crate::acoustic_scene::AcousticScene;
use crate::keyed_rng::{Channel, KeyedRng};
use crate::sensor_error::SensorError;
use crate::sonar_image::SonarImage;
use crate::sonar_parameters::SonarParameters;

/// Where the sonar is and which way it looks, world frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SonarPose {
    /// The transducer's acoustic centre, m.
    pub position_m: Vec3,
    /// `world_from_sonar`: the sonar frame (x boresight, y starboard,
    /// z down, as the Fossen body frame) in world axes.
    pub world_from_sonar: Quat,
}

/// How the head sits on the vehicle.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SonarMount {
    /// Acoustic centre in the body frame (x forward, y starboard, z down),
    /// m: (0.25, 0, −0.15), on top of the frame at the bow, where a
    /// BlueROV2-class vehicle carries it.
    pub position_body_m: DVec3,
    /// Boresight below the body's x axis, rad: 10°. The Gemini's elements
    /// are angled down 10° inside the housing (manual 0703-SOM-00002
    /// §3.1), so a level head looks 10° down, putting the seabed in the
    /// lower half of the fan from a few metres' altitude.
    pub tilt_down_rad: f64,
}

impl Default for SonarMount {
    fn default() -> Self {
        Self {
            position_body_m: DVec3::new(0.25, 0.0, -0.15),
            tilt_down_rad: 10f64.to_radians(),
        }
    }
}

impl SonarMount {
    /// The sonar's world pose on a vehicle at `vehicle_position_m` with
    /// `world_from_body`.
    pub fn pose(&self, vehicle_position_m: DVec3, world_from_body: DQuat) -> SonarPose {
        // A nose-down pitch is negative about the body's starboard axis.
        let body_from_sonar = DQuat::from_rotation_y(-self.tilt_down_rad);
        SonarPose {
            position_m: (vehicle_position_m + world_from_body * self.position_body_m).as_vec3(),
            world_from_sonar: (world_from_body * body_from_sonar).normalize().as_quat(),
        }
    }
}

/// Below this |cos θ| a ray is grazing: its footprint's extent across the
/// beam (azimuth) is capped as at 85° (tan 85° ≈ 11), or a nearly tangent
/// ray would smear its echo over the whole image. (Its extent in
/// elevation is exact: [`ImagingSonar::footprint_m`].)
const MIN_COS_INCIDENCE: f32 = 0.087;

/// One ray of a beam, sonar frame.
#[derive(Clone, Copy, Debug)]
struct BeamRay {
    dir: Vec3,
    /// Unit direction of increasing elevation at this ray.
    e_elevation: Vec3,
}

/// A forward-looking imaging sonar, ready to ping.
#[derive(Clone, Debug)]
pub struct ImagingSonar {
    params: SonarParameters,
    /// `beams × rays_per_beam` rays, beam-major.
    rays: Vec<BeamRay>,
    /// Per beam, the unit direction of increasing azimuth.
    e_azimuth: Vec<Vec3>,
    beam_width_rad: f32,
    ray_spacing_rad: f32,
}

impl ImagingSonar {
    /// A sonar with these parameters, or the first field out of bounds.
    pub fn new(params: SonarParameters) -> Result<Self, SensorError> {
        params.validate()?;
        let fov_h = params.fov_h_deg.to_radians();
        let fov_v = params.fov_v_deg.to_radians();
        let beam_width_rad = fov_h / params.beams as f32;
        let ray_spacing_rad = fov_v / params.rays_per_beam as f32;
        let mut rays = Vec::with_capacity(params.beams * params.rays_per_beam);
        let mut e_azimuth = Vec::with_capacity(params.beams);
        for b in 0..params.beams {
            let az = -0.5 * fov_h + (b as f32 + 0.5) * beam_width_rad;
            let (sa, ca) = az.sin_cos();
            e_azimuth.push(Vec3::new(-sa, ca, 0.0));
            for k in 0..params.rays_per_beam {
                // Elevation up is −z in the sonar frame.
                let el = -0.5 * fov_v + (k as f32 + 0.5) * ray_spacing_rad;
                let (se, ce) = el.sin_cos();
                rays.push(BeamRay {
                    dir: Vec3::new(ce * ca, ce * sa, -se),
                    e_elevation: Vec3::new(-se * ca, -se * sa, -ce),
                });
            }
        }
        Ok(Self {
            params,
            rays,
            e_azimuth,
            beam_width_rad,
            ray_spacing_rad,
        })
    }

    /// The parameters it was built with.
    pub fn parameters(&self) -> &SonarParameters {
        &self.params
    }

    /// One ping from `pose` into `scene`: a pure function of the scene,
    /// the pose, the parameters, `seed` and `ping_index` (speckle is drawn
    /// per (seed, ping, beam), so it does not depend on evaluation order).
    pub fn ping<S: AcousticScene + ?Sized>(
        &self,
        scene: &S,
        pose: &SonarPose,
        seed: u64,
        ping_index: u64,
    ) -> SonarImage {
        let p = &self.params;
        let mut image = SonarImage::blank(p);
        let k_rays = p.rays_per_beam;
        let per_ray = 1.0 / k_rays as f32;
        let gain = 10f32.powf(p.gain_db / 10.0);
        let noise = 10f32.powf(p.noise_floor_db / 10.0);
        let q = pose.world_from_sonar;
        let origin = pose.position_m;
        for (b, row) in image.intensity.chunks_exact_mut(p.bins).enumerate() {
            let e_az = q * self.e_azimuth[b];
            for ray in &self.rays[b * k_rays..(b + 1) * k_rays] {
                let dir = q * ray.dir;
                let Some(hit) = scene.cast(origin, dir, p.range_max_m) else {
                    continue;
                };
                let r = hit.distance_m;
                let cos_inc = -dir.dot(hit.normal);
                if r < p.range_min_m || cos_inc <= 0.0 {
                    // Inside the ring-down, or a ray that started inside a
                    // solid or met a surface from behind: it still shadows.
                    continue;
                }
                // Each slice of the footprint returns what its own range
                // and incidence give, so the echo falls as smoothly across
                // a ray's footprint as from ray to ray.
                let per_slice = hit.material.reflectivity() * per_ray / FOOTPRINT_SLICES as f32;
                let (edges, across) = self.footprint_m(dir, q * ray.e_elevation, e_az, &hit);
                for pair in edges.windows(2) {
                    let ((a_m, a_cos), (b_m, b_cos)) = (pair[0], pair[1]);
                    let (near_m, far_m) = (a_m.min(b_m), a_m.max(b_m));
                    let middle = 0.5 * (near_m + far_m);
                    let cos = (0.5 * (a_cos + b_cos)).max(0.0);
                    let echo =
                        per_slice * cos.powf(p.incidence_exponent) * p.transmission_factor(middle);
                    let interval = (near_m - across, middle, far_m + across);
                    deposit(row, (p.range_min_m, p.bin_width_m()), interval, echo);
                }
            }
            let mut rng = KeyedRng::new(seed, Channel::Sonar, ping_index, b as u64);
            for v in row.iter_mut() {
                *v = gain * (*v + noise) * rng.exponential();
            }
        }
        image
    }
}

/// Slices of equal elevation a ray's footprint is laid down in: the echo
/// a slice carries falls on the range its slice covers, so the density
/// along the range follows dθ/dr inside the footprint as well as from
/// ray to ray (one slice made a staircase at grazing incidence).
const FOOTPRINT_SLICES: usize = 4;

impl ImagingSonar {
    /// Where a ray's footprint lies in range on the surface it hit, m: in
    /// elevation exactly, the ranges at which [`FOOTPRINT_SLICES`] + 1
    /// directions from the ray's lower to its upper edge (half the ray
    /// spacing either side) meet the hit's tangent plane, each with its
    /// cosine of incidence there; and the half
    /// width the beam's azimuth adds either side, to first order
    /// `r δφ |n·e_φ| / 2|n·d|`. At grazing incidence the elevation edges
    /// part widely and unevenly (a floor 0.25 m below, met at 2°: 5.4 to
    /// 9.3 m for a ray centred at 7.2 m), which is what joins the rays'
    /// returns into one floor; a first-order extent centred on the hit,
    /// capped at 85° as it was, left an empty band between every two rays.
    /// An edge that misses the plane, or one past half or twice the hit's
    /// range, stops there, so a ray grazing a pile's flank does not spread
    /// its echo over the image.
    fn footprint_m(
        &self,
        dir: Vec3,
        e_el: Vec3,
        e_az: Vec3,
        hit: &crate::acoustic_scene::AcousticHit,
    ) -> ([(f32, f32); FOOTPRINT_SLICES + 1], f32) {
        let r = hit.distance_m;
        let cos_inc = -dir.dot(hit.normal);
        // The plane's distance from the sonar, along its normal.
        let plane_m = r * cos_inc;
        let half = 0.5 * self.ray_spacing_rad;
        let edges = std::array::from_fn(|k| {
            let side = 2.0 * k as f32 / FOOTPRINT_SLICES as f32 - 1.0;
            let towards = -(dir + e_el * (side * half)).normalize().dot(hit.normal);
            let range_m = if towards * 2.0 * r > plane_m {
                (plane_m / towards).clamp(0.5 * r, 2.0 * r)
            } else {
                2.0 * r
            };
            (range_m, towards)
        });
        let across = 0.5 * r * self.beam_width_rad * hit.normal.dot(e_az).abs()
            / cos_inc.max(MIN_COS_INCIDENCE);
        (edges, across)
    }
}

/// Adds `echo` to the bins that the range interval `near..far` (about the
/// hit at `r`) covers, in proportion to the overlap; an interval narrower
/// than a bin goes whole into the bin holding `r`.
fn deposit(
    row: &mut [f32],
    (range_min_m, bin_m): (f32, f32),
    (near_m, r, far_m): (f32, f32, f32),
    echo: f32,
) {
    let bins = row.len();
    let to_bin = |range: f32| (range - range_min_m) / bin_m;
    let extent_m = far_m - near_m;
    if extent_m <= bin_m {
        let i = to_bin(r) as usize;
        if i < bins {
            row[i] += echo;
        }
        return;
    }
    let lo = to_bin(near_m).max(0.0);
    let hi = to_bin(far_m).min(bins as f32);
    if hi <= lo {
        return;
    }
    let per_bin = echo * bin_m / extent_m;
    let (first, last) = (lo as usize, (hi.ceil() as usize).min(bins));
    for (i, v) in row.iter_mut().enumerate().take(last).skip(first) {
        let overlap = (hi.min(i as f32 + 1.0) - lo.max(i as f32)).max(0.0);
        *v += per_bin * overlap;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deposit_keeps_the_energy_inside_the_image() {
        let mut row = vec![0.0f32; 100];
        deposit(&mut row, (0.0, 0.1), (4.5, 5.0, 5.5), 2.0);
        let total: f32 = row.iter().sum();
        assert!((total - 2.0).abs() < 1e-5, "{total}");
        assert!(row[44] == 0.0 && row[45] > 0.0 && row[54] > 0.0 && row[55] == 0.0);
        let mut row = vec![0.0f32; 100];
        deposit(&mut row, (0.0, 0.1), (5.035, 5.04, 5.045), 1.0);
        assert_eq!(row[50], 1.0);
    }

    #[test]
    fn mount_tilts_the_boresight_down() {
        let pose = SonarMount {
            position_body_m: DVec3::ZERO,
            tilt_down_rad: 30f64.to_radians(),
        }
        .pose(DVec3::ZERO, DQuat::IDENTITY);
        // Body z is down: a boresight tilted down has +z.
        let x = pose.world_from_sonar * Vec3::X;
        assert!(
            (x - Vec3::new(30f32.to_radians().cos(), 0.0, 30f32.to_radians().sin())).length()
                < 1e-5
        );
    }
}
