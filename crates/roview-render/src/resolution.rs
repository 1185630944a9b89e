//! Dynamic resolution: a window's scene drawn at a fraction of its
//! preset's render scale while the machine cannot hold the frame rate, as
//! console games hold theirs. The pilot's stick feel needs a steady
//! frame rate more than the last pixels: an inspection ROV's own video
//! is 25–30 frames a second (PAL/NTSC cameras, and the HD ones most
//! inspection-class vehicles carry run at 30), so a window holds 30.
//!
//! `ResolutionGovernor` is fed each frame's wall time by the front end
//! (the sim never sees it: only the picture's sharpness depends on the
//! machine) and answers with the scale for the next frame, one of
//! `RESOLUTION_LEVELS`, which `RenderScene::resolution_scale` carries to
//! the display path. It keeps a model of the frame, a part that does not
//! depend on the scene's pixels plus a part that grows with their count
//! (`t = fixed + per_area · s²`), whose slope it learns from what each
//! change of level did; it steps down at once to the level the model
//! says fits, and up only when the model says the level above fits with
//! room to spare and a few seconds have passed since the last step down,
//! so it settles rather than hunts.

/// The multipliers of the preset's render scale (per axis) the governor
/// chooses from: 1 down to 0.6 (0.36 of the pixels). Few levels, so each
/// is a target set kept between frames, not one made every frame.
pub const RESOLUTION_LEVELS: [f32; 5] = [1.0, 0.9, 0.8, 0.7, 0.6];

/// The frame rate a window holds when it can, fps.
pub const HELD_FRAME_RATE_FPS: f64 = 30.0;

/// Frames averaged after a change of level before the next decision (the
/// first frames at a new size pay for its targets).
const SETTLE_FRAMES: u32 = 12;
/// Frames after a step down before a step up may follow.
const HOLD_AFTER_DOWN_FRAMES: u32 = 90;
/// The smoothing weight of each frame in the running mean.
const SMOOTHING: f64 = 0.15;
/// Over budget by this factor: step down.
const DOWN_ABOVE: f64 = 1.05;
/// The level chosen on a step down is one the model puts within this
/// share of the budget; a step up needs the one above within it.
const FIT_WITHIN: f64 = 0.92;

/// Chooses the render scale multiplier frame by frame (see the module).
#[derive(Clone, Debug)]
pub struct ResolutionGovernor {
    budget_ms: f64,
    level: usize,
    /// The running mean frame time at this level, once a frame came.
    mean_ms: Option<f64>,
    frames_at_level: u32,
    hold_up_frames: u32,
    /// The frame's cost per unit of relative area (`s²`), ms.
    per_area_ms: Option<f64>,
    /// The level left and its settled mean, for learning the slope.
    left: Option<(usize, f64)>,
}

impl ResolutionGovernor {
    /// A governor holding `fps` (at least 1), starting at full scale.
    pub fn new(fps: f64) -> Self {
        let fps = if fps.is_finite() { fps.max(1.0) } else { 1.0 };
        Self {
            budget_ms: 1e3 / fps,
            level: 0,
            mean_ms: None,
            frames_at_level: 0,
            hold_up_frames: 0,
            per_area_ms: None,
            left: None,
        }
    }

    /// The multiplier for the next frame.
    pub fn scale(&self) -> f32 {
        RESOLUTION_LEVELS[self.level]
    }

    /// Takes the wall time of the frame just shown, ms, and returns the
    /// multiplier for the next. Times that are not a positive number are
    /// ignored; one longer than twice the budget (a hitch: a pipeline
    /// made, a file saved) counts as twice the budget, so a single stall
    /// does not cost the picture.
    pub fn observe(&mut self, frame_ms: f64) -> f32 {
        if !(frame_ms.is_finite() && frame_ms > 0.0) {
            return self.scale();
        }
        let x = frame_ms.min(2.0 * self.budget_ms);
        let mean = self.mean_ms.map_or(x, |m| m + SMOOTHING * (x - m));
        self.mean_ms = Some(mean);
        self.frames_at_level = self.frames_at_level.saturating_add(1);
        self.hold_up_frames = self.hold_up_frames.saturating_sub(1);
        if self.frames_at_level < SETTLE_FRAMES {
            return self.scale();
        }
        self.learn(mean);
        let area = |level: usize| f64::from(RESOLUTION_LEVELS[level]).powi(2);
        // The slope until one is learnt: the whole frame scales with the
        // pixels (the pessimistic guess: it steps down far enough).
        let per_area = self.per_area_ms.unwrap_or(mean / area(self.level));
        let predicted = |level: usize| mean + per_area * (area(level) - area(self.level));
        let fits = |level: usize| predicted(level) <= FIT_WITHIN * self.budget_ms;
        if mean > DOWN_ABOVE * self.budget_ms && self.level + 1 < RESOLUTION_LEVELS.len() {
            let to = (self.level + 1..RESOLUTION_LEVELS.len())
                .find(|&l| fits(l))
                .unwrap_or(RESOLUTION_LEVELS.len() - 1);
            self.change_to(to, mean);
            self.hold_up_frames = HOLD_AFTER_DOWN_FRAMES;
        } else if self.level > 0 && self.hold_up_frames == 0 && fits(self.level - 1) {
            self.change_to(self.level - 1, mean);
        }
        self.scale()
    }

    /// After a change of level, once this one's mean settled: the slope
    /// between the two levels' means, averaged with what was known.
    fn learn(&mut self, mean: f64) {
        let Some((from, from_mean)) = self.left.take() else {
            return;
        };
        let d_area = f64::from(RESOLUTION_LEVELS[from]).powi(2)
            - f64::from(RESOLUTION_LEVELS[self.level]).powi(2);
        if d_area.abs() < 1e-6 {
            return;
        }
        let slope = ((from_mean - mean) / d_area).max(0.0);
        self.per_area_ms = Some(self.per_area_ms.map_or(slope, |s| 0.5 * (s + slope)));
    }

    fn change_to(&mut self, level: usize, mean: f64) {
        self.left = Some((self.level, mean));
        self.level = level;
        self.mean_ms = None;
        self.frames_at_level = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A frame of `fixed + per_area · s²` ms at multiplier `s`, with a
    /// deterministic ±`noise` share of jitter (an LCG, seeded).
    fn fly(
        governor: &mut ResolutionGovernor,
        (fixed, per_area, noise): (f64, f64, f64),
        frames: usize,
    ) -> (Vec<f32>, usize) {
        let mut seed = 0x2545_f491_u64;
        let mut scales = Vec::with_capacity(frames);
        let mut changes = 0;
        let mut s = governor.scale();
        for _ in 0..frames {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            let jitter = ((seed >> 33) as f64 / (1u64 << 31) as f64 - 0.5) * 2.0 * noise;
            let t = (fixed + per_area * f64::from(s).powi(2)) * (1.0 + jitter);
            let next = governor.observe(t);
            changes += usize::from(next != s);
            s = next;
            scales.push(s);
        }
        (scales, changes)
    }

    /// The highest level whose noiseless frame fits the budget.
    fn best_level(fixed: f64, per_area: f64, budget_ms: f64) -> f32 {
        RESOLUTION_LEVELS
            .into_iter()
            .find(|s| fixed + per_area * f64::from(*s).powi(2) <= budget_ms)
            .unwrap_or(RESOLUTION_LEVELS[RESOLUTION_LEVELS.len() - 1])
    }

    #[test]
    fn a_machine_that_falls_behind_settles_on_the_sharpest_level_that_holds_the_rate() {
        // A software rasteriser's frame: ~20 ms that no resolution saves
        // (post and the HUD at the window's size) and ~24 ms of scene.
        for (fixed, per_area) in [(20.0, 24.0), (10.0, 40.0), (25.0, 12.0)] {
            let mut g = ResolutionGovernor::new(30.0);
            let (scales, changes) = fly(&mut g, (fixed, per_area, 0.05), 1200);
            let want = best_level(fixed, per_area, FIT_WITHIN * 1e3 / 30.0);
            let last = scales[scales.len() - 1];
            assert!(
                (last - want).abs() < 1e-6 || (last - (want + 0.1)).abs() < 1e-6,
                "fixed {fixed}, per area {per_area}: settled at {last}, the best fit is {want}"
            );
            // Settled: the last 600 frames at one level, few changes all told.
            assert!(
                scales[600..].iter().all(|s| *s == last),
                "{fixed}/{per_area} hunts"
            );
            assert!(changes <= 4, "{fixed}/{per_area}: {changes} changes");
            let t = fixed + per_area * f64::from(last).powi(2);
            assert!(
                t <= 1e3 / 30.0 * DOWN_ABOVE,
                "{t} ms a frame at the level held"
            );
        }
    }

    #[test]
    fn a_machine_that_keeps_up_draws_at_full_scale() {
        let mut g = ResolutionGovernor::new(30.0);
        let (scales, changes) = fly(&mut g, (5.0, 15.0, 0.1), 600);
        assert!(scales.iter().all(|s| *s == 1.0));
        assert_eq!(changes, 0);
    }

    #[test]
    fn a_machine_that_cannot_keep_up_goes_no_lower_than_the_floor() {
        let mut g = ResolutionGovernor::new(30.0);
        let (scales, _) = fly(&mut g, (60.0, 20.0, 0.05), 600);
        assert_eq!(scales[599], RESOLUTION_LEVELS[RESOLUTION_LEVELS.len() - 1]);
    }

    #[test]
    fn a_stall_or_a_nonsense_time_does_not_cost_the_picture() {
        let mut g = ResolutionGovernor::new(30.0);
        fly(&mut g, (5.0, 15.0, 0.0), 100);
        for t in [5000.0, f64::NAN, -3.0, 0.0, f64::INFINITY] {
            assert_eq!(g.observe(t), 1.0, "after a frame of {t} ms");
            fly(&mut g, (5.0, 15.0, 0.0), 3);
        }
    }

    #[test]
    fn when_the_load_goes_the_picture_comes_back() {
        let mut g = ResolutionGovernor::new(30.0);
        let (slow, _) = fly(&mut g, (20.0, 24.0, 0.02), 400);
        assert!(slow[399] < 1.0);
        let (fast, _) = fly(&mut g, (4.0, 12.0, 0.02), 800);
        assert_eq!(fast[799], 1.0);
    }
}
