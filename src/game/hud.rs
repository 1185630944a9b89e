//! Everything the trainee sees over the picture, in egui: the launch menu,
//! the settings panel, the dive's HUD (paper Figure 4), the pause menu and
//! the results screen. Each screen is a function of plain data in and the
//! player's choice out; the game loop carries the choices out.

use egui::{Align2, Color32, FontId, RichText, Stroke, Vec2, pos2, vec2};
use roview_game::{
    Device, HudToggles, ResultsLayout, ResultsView, Settings, control_guide, fouling_description,
};
use roview_ocean::Quality;
use roview_sim::TetherState;

/// The product's look: deep-water blue panels, a sea-green accent, amber
/// for warnings, generous type.
pub const ACCENT: Color32 = Color32::from_rgb(64, 200, 170);
/// Warnings (strain, snags).
pub const WARN: Color32 = Color32::from_rgb(255, 176, 32);
/// Alarms (limits).
pub const ALARM: Color32 = Color32::from_rgb(240, 80, 64);
const PANEL: Color32 = Color32::from_rgba_premultiplied(6, 22, 34, 210);
const TEXT: Color32 = Color32::from_rgb(222, 236, 240);

/// Installs the product's style.
pub fn style(ctx: &egui::Context) {
    let mut style = (*ctx.global_style()).clone();
    style.visuals = egui::Visuals::dark();
    style.visuals.override_text_color = Some(TEXT);
    style.visuals.window_fill = PANEL;
    style.visuals.panel_fill = PANEL;
    style.visuals.window_stroke = Stroke::new(1.0, ACCENT.linear_multiply(0.5));
    style.visuals.selection.bg_fill = ACCENT.linear_multiply(0.6);
    style.visuals.widgets.hovered.bg_stroke = Stroke::new(1.0, ACCENT);
    style.spacing.item_spacing = vec2(10.0, 8.0);
    style.spacing.button_padding = vec2(14.0, 6.0);
    for (text_style, size) in [
        (egui::TextStyle::Heading, 26.0),
        (egui::TextStyle::Body, 16.0),
        (egui::TextStyle::Button, 17.0),
        (egui::TextStyle::Small, 12.0),
        (egui::TextStyle::Monospace, 15.0),
    ] {
        style
            .text_styles
            .insert(text_style, FontId::proportional(size));
    }
    // Menus appear at once: no fade-in (and screenshots see them).
    style.animation_time = 0.0;
    ctx.set_global_style(style);
}

fn card(title: &str) -> egui::Window<'_> {
    egui::Window::new(title)
        .title_bar(false)
        .resizable(false)
        .collapsible(false)
        .frame(
            egui::Frame::window(&egui::Style::default())
                .fill(PANEL)
                .stroke(Stroke::new(1.0, ACCENT.linear_multiply(0.4)))
                .corner_radius(10.0)
                .inner_margin(18.0)
                // No drop shadow: its soft edge is a wide band of blended
                // triangles round every panel that cost a software
                // rasteriser (lavapipe) more than the rest of the HUD.
                .shadow(egui::Shadow::NONE),
        )
}

/// The sonar fan's sizes on the HUD, px, which B steps through: a
/// corner glance, a console's side panel, and half the screen for
/// finding a hull in murk.
pub const SONAR_FAN_SIZES_PX: [(u32, u32); 3] = [(320, 180), (400, 225), (640, 360)];

/// The size the fan starts at.
pub const SONAR_FAN_DEFAULT: usize = 1;

/// What the sonar panel shows.
pub struct SonarPanel {
    /// The fan, drawn at `size_px`.
    pub texture: egui::TextureHandle,
    /// Its size, px.
    pub size_px: (u32, u32),
    /// The range set, m.
    pub range_m: f32,
    /// The gain set, dB.
    pub gain_db: f32,
    /// The fan's width, degrees.
    pub fov_deg: f32,
}

/// The forward-looking sonar's fan, bottom centre, where a pilot's
/// console puts it beside the camera, under the range and gain set.
pub fn sonar(ctx: &egui::Context, panel: &SonarPanel) {
    let (w, h) = panel.size_px;
    egui::Area::new(egui::Id::unique("sonar"))
        .anchor(Align2::CENTER_BOTTOM, vec2(0.0, -12.0))
        .show(ctx, |ui| {
            egui::Frame::new()
                .fill(PANEL)
                .stroke(Stroke::new(1.0, ACCENT.linear_multiply(0.4)))
                .corner_radius(8.0)
                .inner_margin(6.0)
                .show(ui, |ui| {
                    let title = format!(
                        "Sonar · {:.0} m · gain {:+.0} dB · {:.0}°",
                        panel.range_m, panel.gain_db, panel.fov_deg
                    );
                    ui.label(RichText::new(title).small().color(ACCENT));
                    ui.add(
                        egui::Image::new(&panel.texture)
                            .fit_to_exact_size(vec2(w as f32, h as f32)),
                    );
                });
        });
}

/// What the launch menu asked for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MenuChoice {
    /// Start the dive.
    Dive,
    /// Open the settings.
    Settings,
    /// Show the trainee's progress.
    Progress,
    /// Quit the game.
    Quit,
}

/// The launch menu: vessel, water, fouling, current, dive.
pub fn menu(
    ctx: &egui::Context,
    settings: &mut Settings,
    vessels: &[(String, String)],
    trainees: &[String],
) -> Option<MenuChoice> {
    let mut choice = None;
    card("menu")
        .anchor(Align2::LEFT_TOP, vec2(32.0, 24.0))
        .fixed_size(vec2(400.0, 0.0))
        .show(ctx, |ui| {
            ui.horizontal(|ui| {
                ui.label(RichText::new("ROView").size(34.0).color(ACCENT).strong());
                ui.label(RichText::new("hull inspection pilot training").weak());
            });
            ui.add_space(4.0);
            ui.label(RichText::new("Vessel").strong());
            ui.horizontal_wrapped(|ui| {
                for (name, title) in vessels {
                    let selected = settings.vessel == *name;
                    if ui.selectable_label(selected, title).clicked() {
                        settings.vessel = name.clone();
                    }
                }
            });
            ui.add_space(4.0);
            ui.label(RichText::new("Water visibility").strong());
            ui.add(
                egui::Slider::new(&mut settings.visibility_m, 35.0..=5.0)
                    .suffix(" m")
                    .step_by(1.0),
            );
            ui.label(
                RichText::new(visibility_words(settings.visibility_m))
                    .small()
                    .weak(),
            );
            ui.add_space(4.0);
            ui.label(RichText::new("Hull fouling").strong());
            ui.add(egui::Slider::new(&mut settings.fouling_lof, 0..=5).prefix("LoF "));
            ui.label(
                RichText::new(fouling_description(settings.fouling_lof))
                    .small()
                    .weak(),
            );
            ui.add_space(4.0);
            ui.label(RichText::new("Current").strong());
            ui.add(
                egui::Slider::new(&mut settings.current_kn, 0.0..=2.0)
                    .suffix(" kn")
                    .step_by(0.1),
            );
            ui.add_space(4.0);
            ui.horizontal(|ui| {
                ui.label(RichText::new("Trainee").strong());
                ui.add(
                    egui::TextEdit::singleline(&mut settings.trainee)
                        .hint_text("name: dives go into their record")
                        .char_limit(roview_game::settings::TRAINEE_NAME_MAX_CHARS)
                        .desired_width(150.0),
                );
                // The trainees the record knows, to pick from.
                if !trainees.is_empty() {
                    egui::ComboBox::from_id_salt("trainees")
                        .selected_text("known")
                        .width(70.0)
                        .show_ui(ui, |ui| {
                            for name in trainees {
                                ui.selectable_value(&mut settings.trainee, name.clone(), name);
                            }
                        });
                }
                if ui.button("Progress").clicked() {
                    choice = Some(MenuChoice::Progress);
                }
            });
            ui.add_space(10.0);
            ui.horizontal(|ui| {
                let dive = egui::Button::new(RichText::new("Dive").size(20.0).strong())
                    .fill(ACCENT.linear_multiply(0.55))
                    .min_size(vec2(140.0, 40.0));
                if ui.add(dive).clicked() {
                    choice = Some(MenuChoice::Dive);
                }
                if ui.button("Settings").clicked() {
                    choice = Some(MenuChoice::Settings);
                }
                if ui.button("Quit").clicked() {
                    choice = Some(MenuChoice::Quit);
                }
            });
        });
    choice
}

fn visibility_words(v: f64) -> &'static str {
    match v {
        v if v >= 25.0 => "Clear open water",
        v if v >= 15.0 => "Typical harbour",
        v if v >= 9.0 => "Murky: keep close to the hull",
        _ => "Very murky: a metre or two of sight",
    }
}

/// The settings panel; true when the player closes it.
pub fn settings_panel(ctx: &egui::Context, settings: &mut Settings, audio: bool) -> bool {
    let mut done = false;
    card("settings")
        .anchor(Align2::CENTER_CENTER, Vec2::ZERO)
        .fixed_size(vec2(420.0, 0.0))
        .show(ctx, |ui| {
            ui.heading("Settings");
            ui.add_space(6.0);
            ui.label(RichText::new("Video").strong());
            ui.horizontal(|ui| {
                for (q, name) in [
                    (Quality::Low, "Low"),
                    (Quality::Medium, "Medium"),
                    (Quality::High, "High"),
                ] {
                    ui.selectable_value(&mut settings.quality, q, name);
                }
            });
            ui.checkbox(&mut settings.vsync, "Vertical sync");
            ui.checkbox(
                &mut settings.dynamic_resolution,
                "Hold 30 fps (a softer picture while the machine falls behind)",
            );
            ui.checkbox(&mut settings.fullscreen, "Fullscreen (F11)");
            ui.add_space(6.0);
            ui.label(RichText::new("Controls").strong());
            ui.add(egui::Slider::new(&mut settings.dead_zone, 0.0..=0.5).text("stick dead zone"));
            ui.checkbox(
                &mut settings.squared_response,
                "Squared stick response (fine control near centre)",
            );
            ui.add_space(6.0);
            ui.label(RichText::new("Sound").strong());
            if audio {
                ui.add(egui::Slider::new(&mut settings.volume, 0.0..=1.0).text("volume"));
                ui.checkbox(&mut settings.muted, "Mute");
            } else {
                ui.label(RichText::new("No audio device: running silently").weak());
            }
            ui.add_space(6.0);
            ui.label(RichText::new("HUD (H toggles all)").strong());
            let h = &mut settings.hud;
            ui.horizontal_wrapped(|ui| {
                ui.checkbox(&mut h.telemetry, "Telemetry");
                ui.checkbox(&mut h.mission, "Mission");
                ui.checkbox(&mut h.stream, "Stream");
                ui.checkbox(&mut h.reticle, "Reticle");
                ui.checkbox(&mut h.tether, "Tether");
                ui.checkbox(&mut h.controls, "Controls");
            });
            ui.add_space(10.0);
            if ui.button("Done").clicked() {
                done = true;
            }
        });
    done
}

/// What the HUD shows this frame.
pub struct HudData {
    /// Compass heading, degrees.
    pub heading_deg: f64,
    /// The depth sensor's depth, m (none before its first reading).
    pub depth_m: Option<f64>,
    /// The DVL's altitude over the bottom, m, when it has lock.
    pub altitude_m: Option<f64>,
    /// The DVL's surge over ground, m/s, when it has lock.
    pub surge_mps: Option<f64>,
    /// The DVL's heave over ground, m/s, + up, when it has lock.
    pub heave_up_mps: Option<f64>,
    /// The last USBL fix: (east, north, m; its age, s).
    pub fix: Option<(f64, f64, f64)>,
    /// Yaw rate, °/s.
    pub yaw_rate_dps: f64,
    /// Camera tilt, degrees.
    pub tilt_deg: f64,
    /// (score, captured, total).
    pub mission: Option<(u32, usize, usize)>,
    /// Dive clock, s.
    pub dive_s: f64,
    /// (URL, viewers, fps) when streaming.
    pub stream: Option<(String, usize, f64)>,
    /// The reticle's lock: name and screen position (−1..1, right, up).
    pub lock: Option<(String, f32, f32)>,
    /// (deployed m, capacity m, strain 0..1, state).
    pub tether: Option<(f64, f64, f64, TetherState)>,
    /// The heading's net turns since the dive began, + clockwise: the
    /// turns counter a tether-managing pilot watches.
    pub turns: f64,
    /// The device in use, for the control guide.
    pub device: Device,
    /// A short message in the middle (deploy cues, captures).
    pub cue: Option<String>,
    /// Lamps on.
    pub lights: bool,
    /// Heading hold: `None` off, `Some(None)` on and waiting for the turn
    /// to settle, `Some(Some(deg))` holding that heading.
    pub heading_hold: Option<Option<f64>>,
    /// Depth hold: `None` off, `Some(None)` on and waiting for the climb
    /// or descent to stop (or the stick in use), `Some(Some(m))` holding
    /// that depth.
    pub depth_hold: Option<Option<f64>>,
    /// The deployment splash: its age, s, and where it is on screen
    /// (x, y in −1..1, right and up; its depth along the view, m).
    pub splash: Option<(f64, f32, f32, f32)>,
}

/// The dive's HUD.
pub fn hud(ctx: &egui::Context, d: &HudData, show: &HudToggles, visible: bool) {
    let screen = ctx.content_rect();
    let painter = ctx.layer_painter(egui::LayerId::new(
        egui::Order::Background,
        egui::Id::unique("hud"),
    ));
    if let Some(cue) = &d.cue {
        painter.text(
            pos2(screen.center().x, screen.top() + screen.height() * 0.3),
            Align2::CENTER_CENTER,
            cue,
            FontId::proportional(28.0),
            Color32::WHITE,
        );
    }
    if let Some((age, x, y, depth)) = d.splash {
        spray(&painter, screen, age as f32, (x, y), depth);
    }
    if !visible {
        return;
    }
    if show.reticle {
        reticle(&painter, screen, d.lock.as_ref());
    }
    if show.telemetry {
        telemetry_card(ctx, d);
    }
    if show.mission {
        mission_bar(ctx, d);
    }
    if show.stream
        && let Some(stream) = &d.stream
    {
        stream_card(ctx, stream);
    }
    if show.tether
        && let Some(tether) = &d.tether
    {
        tether_card(ctx, tether, d.turns);
    }
    if show.controls {
        controls_card(ctx, &d.device);
    }
}

/// The vehicle's state, top left: the heading tape and a row a reading.
fn telemetry_card(ctx: &egui::Context, d: &HudData) {
    card("telemetry")
        .anchor(Align2::LEFT_TOP, vec2(16.0, 60.0))
        .fixed_size(vec2(210.0, 0.0))
        .show(ctx, |ui| {
            heading_tape(ui, d.heading_deg);
            let row = |ui: &mut egui::Ui, k: &str, v: String| {
                ui.horizontal(|ui| {
                    ui.label(RichText::new(k).weak());
                    ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                        ui.label(RichText::new(v).monospace().strong());
                    });
                });
            };
            row(ui, "Heading", format!("{:03.0}°", d.heading_deg));
            row(ui, "Depth", metres(d.depth_m, 1));
            row(
                ui,
                "Altitude",
                d.altitude_m
                    .map_or("no lock".into(), |a| format!("{a:.1} m")),
            );
            let over_ground = |v: Option<f64>| {
                v.map_or("no lock".into(), |v| {
                    format!("{:+.2} m/s", no_minus_zero(v, 0.005))
                })
            };
            row(ui, "Surge", over_ground(d.surge_mps));
            row(ui, "Heave", over_ground(d.heave_up_mps));
            row(ui, "USBL", usbl_fix(d.fix));
            row(
                ui,
                "Yaw rate",
                format!("{:+.0} °/s", no_minus_zero(d.yaw_rate_dps, 0.5)),
            );
            row(
                ui,
                "Camera tilt",
                format!("{:+.0}°", no_minus_zero(d.tilt_deg, 0.5)),
            );
            row(ui, "Lamps", if d.lights { "on" } else { "off" }.into());
            let hold = match d.heading_hold {
                None => "off".to_owned(),
                Some(None) => "on".to_owned(),
                Some(Some(deg)) => format!("{deg:03.0}°"),
            };
            row(ui, "Heading hold", hold);
            let depth = match d.depth_hold {
                None => "off".to_owned(),
                Some(None) => "on".to_owned(),
                Some(Some(m)) => format!("{m:.1} m"),
            };
            row(ui, "Depth hold", depth);
        });
}

/// The mission's progress and the dive clock, top centre.
fn mission_bar(ctx: &egui::Context, d: &HudData) {
    egui::Area::new(egui::Id::unique("mission"))
        .anchor(Align2::CENTER_TOP, vec2(0.0, 12.0))
        .show(ctx, |ui| {
            egui::Frame::new()
                .fill(PANEL)
                .corner_radius(8.0)
                .inner_margin(vec2(16.0, 6.0))
                .show(ui, |ui| {
                    ui.horizontal(|ui| {
                        if let Some((score, captured, total)) = d.mission {
                            ui.label(
                                RichText::new(format!("GA components {captured}/{total}")).strong(),
                            );
                            ui.separator();
                            ui.label(RichText::new(format!("Score {score}")).strong());
                            ui.separator();
                        }
                        ui.label(
                            RichText::new(roview_game::mm_ss(d.dive_s))
                                .monospace()
                                .strong(),
                        );
                    });
                });
        });
}

/// Where the instructor's stream is served and who watches, top right.
fn stream_card(ctx: &egui::Context, (url, viewers, fps): &(String, usize, f64)) {
    card("stream")
        .anchor(Align2::RIGHT_TOP, vec2(-16.0, 60.0))
        .show(ctx, |ui| {
            ui.label(RichText::new("Instructor stream").strong().color(ACCENT));
            ui.label(RichText::new(url).monospace().small());
            ui.label(format!("{viewers} watching · {fps:.0} fps"));
        });
}

/// The umbilical: paid out, turns, reel and strain, and its state.
fn tether_card(
    ctx: &egui::Context,
    (deployed, capacity, strain, state): &(f64, f64, f64, TetherState),
    turns: f64,
) {
    card("tether")
        .anchor(Align2::LEFT_BOTTOM, vec2(16.0, -16.0))
        .fixed_size(vec2(240.0, 0.0))
        .show(ctx, |ui| {
            ui.label(RichText::new("Umbilical").strong());
            ui.label(format!("{deployed:.1} m out of {capacity:.0} m"));
            // A full circle one way twists the cable once round the
            // vehicle: unwind before it comes to that.
            let turns = no_minus_zero(turns, 0.05);
            let colour = if turns.abs() >= 1.0 { WARN } else { TEXT };
            ui.label(RichText::new(format!("Turns {turns:+.1}")).color(colour));
            ui.add(
                egui::ProgressBar::new((deployed / capacity.max(1.0)) as f32)
                    .text("reel")
                    .fill(ACCENT.linear_multiply(0.6)),
            );
            let colour = match (*strain, state) {
                (_, TetherState::Snagged) => ALARM,
                (s, _) if s > 0.8 => ALARM,
                (s, _) if s > 0.5 => WARN,
                _ => ACCENT,
            };
            ui.add(
                egui::ProgressBar::new(*strain as f32)
                    .text("strain")
                    .fill(colour),
            );
            let (text, colour) = match state {
                TetherState::Snagged => ("SNAGGED: back out the way you came", ALARM),
                TetherState::ReachLimit => ("At the reach limit: paying out", WARN),
                TetherState::Slack => ("Slack", TEXT),
            };
            ui.label(RichText::new(text).color(colour).strong());
        });
}

/// The control guide for the device in use, bottom right.
fn controls_card(ctx: &egui::Context, device: &Device) {
    card("controls")
        .anchor(Align2::RIGHT_BOTTOM, vec2(-16.0, -16.0))
        .show(ctx, |ui| {
            let name = match device {
                Device::Keyboard => "Keyboard".to_owned(),
                Device::Gamepad { name } => name.clone(),
            };
            ui.label(RichText::new(name).strong().color(ACCENT));
            egui::Grid::new("guide")
                .spacing(vec2(10.0, 0.0))
                .show(ui, |ui| {
                    for (control, action) in control_guide(device) {
                        ui.label(RichText::new(control).monospace().small());
                        ui.label(RichText::new(action).small());
                        ui.end_row();
                    }
                });
        });
}

/// The splash of the vehicle entering the water: droplets thrown up and
/// out from the entry point, falling back under gravity and fading over
/// 1.5 s, sized by the distance to the camera.
fn spray(
    painter: &egui::Painter,
    screen: egui::Rect,
    age_s: f32,
    (x, y): (f32, f32),
    depth_m: f32,
) {
    let centre = screen.center();
    let base = pos2(
        centre.x + x * 0.5 * screen.width(),
        centre.y - y * 0.5 * screen.height(),
    );
    // Metres to pixels at that depth (a 60° vertical field of view).
    let px_per_m = 0.5 * screen.height() / (depth_m.max(0.5) * 30f32.to_radians().tan());
    let fade = (1.0 - age_s / 1.5).clamp(0.0, 1.0);
    for i in 0..48u32 {
        // A fixed scatter of launch directions and speeds.
        let h = i.wrapping_mul(2_654_435_761);
        let angle = (h % 1000) as f32 / 1000.0 * std::f32::consts::PI;
        let speed = 1.5 + ((h >> 10) % 1000) as f32 / 1000.0 * 2.5;
        let dx = angle.cos() * speed * 0.6 * age_s;
        let dy = angle.sin() * speed * age_s - 4.9 * age_s * age_s;
        if dy < -0.05 {
            continue;
        }
        let p = base + vec2(dx * px_per_m, -dy * px_per_m);
        let r = (0.03 * px_per_m).clamp(1.5, 6.0);
        painter.circle_filled(p, r, Color32::from_white_alpha((220.0 * fade) as u8));
    }
}

/// A reading that rounds to zero shows as +0, not −0.
/// A reading in metres, or a dash before the first.
fn metres(v: Option<f64>, decimals: usize) -> String {
    v.map_or("—".into(), |v| format!("{v:.decimals$} m"))
}

/// The USBL fix as a pilot reads it: metres east or west and north or
/// south of the harbour's origin, and how old it is when it is stale (a
/// fix a second is the norm; past 3 s the position is suspect).
fn usbl_fix(fix: Option<(f64, f64, f64)>) -> String {
    let Some((east_m, north_m, age_s)) = fix else {
        return "no fix".into();
    };
    let ew = if east_m < 0.0 { 'W' } else { 'E' };
    let ns = if north_m < 0.0 { 'S' } else { 'N' };
    let (e, n) = (east_m.abs(), north_m.abs());
    if age_s > 3.0 {
        format!("{e:.0} {ew} {n:.0} {ns} ({age_s:.0} s old)")
    } else {
        format!("{e:.1} {ew}  {n:.1} {ns}")
    }
}

fn no_minus_zero(x: f64, half_step: f64) -> f64 {
    if x.abs() < half_step { 0.0 } else { x }
}

fn heading_tape(ui: &mut egui::Ui, heading_deg: f64) {
    let (rect, _) = ui.allocate_exact_size(vec2(ui.available_width(), 30.0), egui::Sense::hover());
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 4.0, Color32::from_black_alpha(120));
    let px_per_deg = rect.width() / 90.0;
    let centre = rect.center().x;
    let first = (heading_deg / 5.0).floor() as i64 * 5 - 45;
    for k in 0..=19 {
        let deg = first + 5 * k;
        let x = centre + ((deg as f64 - heading_deg) as f32) * px_per_deg;
        if x < rect.left() || x > rect.right() {
            continue;
        }
        let d = deg.rem_euclid(360);
        let tall = d % 10 == 0;
        painter.line_segment(
            [
                pos2(x, rect.bottom()),
                pos2(x, rect.bottom() - if tall { 8.0 } else { 4.0 }),
            ],
            Stroke::new(1.0, TEXT),
        );
        let label = match d {
            0 => Some("N".to_owned()),
            90 => Some("E".to_owned()),
            180 => Some("S".to_owned()),
            270 => Some("W".to_owned()),
            d if d % 30 == 0 => Some(format!("{d}")),
            _ => None,
        };
        if let Some(label) = label {
            painter.text(
                pos2(x, rect.top() + 9.0),
                Align2::CENTER_CENTER,
                label,
                FontId::monospace(11.0),
                TEXT,
            );
        }
    }
    painter.line_segment(
        [pos2(centre, rect.top()), pos2(centre, rect.bottom())],
        Stroke::new(2.0, ACCENT),
    );
}

fn reticle(painter: &egui::Painter, screen: egui::Rect, lock: Option<&(String, f32, f32)>) {
    let c = screen.center();
    let colour = if lock.is_some() {
        ACCENT
    } else {
        Color32::from_white_alpha(140)
    };
    let stroke = Stroke::new(1.5, colour);
    for (dx, dy) in [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)] {
        painter.line_segment(
            [c + vec2(dx * 8.0, dy * 8.0), c + vec2(dx * 22.0, dy * 22.0)],
            stroke,
        );
    }
    if let Some((name, x, y)) = lock {
        let p = pos2(
            c.x + x * 0.5 * screen.width(),
            c.y - y * 0.5 * screen.height(),
        );
        painter.rect_stroke(
            egui::Rect::from_center_size(p, vec2(56.0, 56.0)),
            4.0,
            Stroke::new(2.0, ACCENT),
            egui::StrokeKind::Middle,
        );
        painter.text(
            p + vec2(0.0, 40.0),
            Align2::CENTER_TOP,
            format!("{name} · capture"),
            FontId::proportional(15.0),
            ACCENT,
        );
    }
}

/// What the pause menu asked for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PauseChoice {
    /// Back to the dive.
    Resume,
    /// Start the same dive again.
    Restart,
    /// End the dive and see the results.
    EndDive,
    /// Open the settings.
    Settings,
    /// Quit the game.
    Quit,
}

/// The pause menu.
pub fn pause(ctx: &egui::Context) -> Option<PauseChoice> {
    let mut choice = None;
    card("pause")
        .anchor(Align2::CENTER_CENTER, Vec2::ZERO)
        .fixed_size(vec2(260.0, 0.0))
        .show(ctx, |ui| {
            ui.vertical_centered_justified(|ui| {
                ui.heading("Paused");
                ui.add_space(8.0);
                for (label, c) in [
                    ("Resume", PauseChoice::Resume),
                    ("Restart dive", PauseChoice::Restart),
                    ("End dive", PauseChoice::EndDive),
                    ("Settings", PauseChoice::Settings),
                    ("Quit", PauseChoice::Quit),
                ] {
                    if ui.button(label).clicked() {
                        choice = Some(c);
                    }
                }
            });
        });
    choice
}

/// What the results screen asked for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ResultsChoice {
    /// The same dive again.
    FlyAgain,
    /// Back to the launch menu.
    Menu,
}

/// The results table in a scroll area the layout sizes (the wheel and a
/// drag scroll it); returns how many rows are wholly on screen.
fn results_table(ui: &mut egui::Ui, view: &ResultsView, layout: &ResultsLayout) -> Option<usize> {
    let out = egui::ScrollArea::vertical()
        .id_salt("results-table")
        .max_height(layout.table_height_px)
        .min_scrolled_height(
            layout
                .table_height_px
                .min(24.0 * (view.rows.len() + 1) as f32),
        )
        .auto_shrink([false, true])
        .show(ui, |ui| {
            egui::Grid::new("points")
                .striped(true)
                .spacing(vec2(14.0, 4.0))
                .min_row_height(layout.row_height_px - 4.0)
                .show(ui, |ui| {
                    for head in ["Component", "Category", "Score", "Framing", "Image"] {
                        ui.label(RichText::new(head).strong());
                    }
                    ui.end_row();
                    for row in &view.rows {
                        ui.label(&row.name);
                        ui.label(RichText::new(&row.category).weak());
                        match &row.capture {
                            Some(c) => {
                                ui.label(format!("{}", c.score));
                                ui.label(format!("{}% at {:.1} m", c.quality_pct, c.distance_m));
                                ui.label(&c.image.verdict);
                            }
                            None => {
                                ui.label(RichText::new("missed").color(WARN));
                                ui.label("");
                                ui.label("");
                            }
                        }
                        ui.end_row();
                    }
                });
        });
    // Rows wholly inside the visible part (the header row counted out),
    // from egui's own layout: what the screenshot test reads.
    let rows = view.rows.len() + 1;
    let row_h = out.content_size.y / rows.max(1) as f32;
    (row_h > 0.0).then(|| {
        let visible = ((out.inner_rect.height() + 0.5) / row_h).floor() as usize;
        visible.min(rows).saturating_sub(1)
    })
}

/// The results screen; `enlarged` is the gallery image shown large.
pub fn results(
    ctx: &egui::Context,
    view: &ResultsView,
    thumbnails: &[egui::TextureHandle],
    enlarged: &mut Option<usize>,
    saved_to: Option<&str>,
    table_rows_shown: &mut Option<usize>,
) -> Option<ResultsChoice> {
    let mut choice = None;
    let screen = ctx.content_rect();
    let layout = ResultsLayout::for_screen(screen.width(), screen.height());
    card("results")
        .anchor(Align2::CENTER_CENTER, Vec2::ZERO)
        .fixed_size(vec2(layout.card_width_px, 0.0))
        .show(ctx, |ui| {
            let h = &view.headline;
            // A dive without a survey (an open-water drill) has no grade,
            // score, components or photographs: only its time and marks.
            let surveyed = !view.rows.is_empty();
            ui.horizontal(|ui| {
                if surveyed {
                    ui.label(RichText::new(h.grade).size(56.0).strong().color(ACCENT));
                }
                ui.vertical(|ui| {
                    if surveyed {
                        ui.label(RichText::new(format!("Score {}", h.score)).size(22.0));
                        ui.label(format!("Coverage {} · dive {}", h.coverage, h.dive_time));
                    } else {
                        ui.label(RichText::new("Dive over").size(22.0));
                        ui.label(format!("dive {}", h.dive_time));
                    }
                    if let Some(dir) = saved_to {
                        ui.label(RichText::new(format!("Saved to {dir}")).small().weak());
                    }
                });
            });
            if let Some((drill, passed)) = &view.drill {
                ui.separator();
                let verdict = if *passed { "passed" } else { "not passed" };
                ui.label(RichText::new(format!("{drill}: {verdict}")).strong());
                egui::Grid::new("marks").striped(true).show(ui, |ui| {
                    for m in &view.marks {
                        ui.label(&m.metric);
                        ui.label(&m.value);
                        ui.label(&m.mark);
                        let (word, colour) = if m.passed {
                            ("pass", ACCENT)
                        } else {
                            ("fail", egui::Color32::from_rgb(248, 113, 113))
                        };
                        ui.label(RichText::new(word).color(colour).strong());
                        ui.end_row();
                    }
                });
            }
            if surveyed {
                ui.separator();
                let shown = results_table(ui, view, &layout);
                if shown.is_some() {
                    *table_rows_shown = shown;
                }
            }
            ui.separator();
            if !view.gallery.is_empty() {
                ui.label(RichText::new("Gallery (click to enlarge)").strong());
            }
            egui::ScrollArea::horizontal().show(ui, |ui| {
                ui.horizontal(|ui| {
                    for (i, (tex, tile)) in thumbnails.iter().zip(&view.gallery).enumerate() {
                        let (tw, th) = layout.thumbnail_px;
                        let image = egui::Image::new(tex).fit_to_exact_size(vec2(tw, th));
                        if ui
                            .add(egui::Button::image(image))
                            .on_hover_text(&tile.caption)
                            .clicked()
                        {
                            *enlarged = Some(i);
                        }
                    }
                });
            });
            ui.add_space(8.0);
            ui.horizontal(|ui| {
                if ui.button("Fly again").clicked() {
                    choice = Some(ResultsChoice::FlyAgain);
                }
                if ui.button("Back to menu").clicked() {
                    choice = Some(ResultsChoice::Menu);
                }
            });
        });
    if let Some(i) = *enlarged
        && let (Some(tex), Some(tile)) = (thumbnails.get(i), view.gallery.get(i))
    {
        let mut open = true;
        egui::Window::new(&tile.caption)
            .collapsible(false)
            .open(&mut open)
            .anchor(Align2::CENTER_CENTER, Vec2::ZERO)
            .show(ctx, |ui| {
                let w = (screen.width() - 120.0).min(960.0);
                ui.add(egui::Image::new(tex).fit_to_exact_size(vec2(w, w * 9.0 / 16.0)));
            });
        if !open {
            *enlarged = None;
        }
    }
    choice
}

#[cfg(test)]
mod tests {
    use super::usbl_fix;

    #[test]
    fn a_usbl_fix_reads_in_compass_halves_and_says_when_it_is_stale() {
        assert_eq!(usbl_fix(None), "no fix");
        assert_eq!(usbl_fix(Some((-20.94, 5.0, 0.4))), "20.9 W  5.0 N");
        assert_eq!(usbl_fix(Some((3.0, -2.96, 0.0))), "3.0 E  3.0 S");
        assert_eq!(usbl_fix(Some((-20.9, 5.0, 7.2))), "21 W 5 N (7 s old)");
    }
}
