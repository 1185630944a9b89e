//! egui over the window's frame: winit events in, the UI's triangles drawn
//! by the product's own painter (`egui_painter`) into the window's frame
//! after the scene (the renderer's overlay hook), so the HUD never reaches
//! the offscreen captures, the gallery or the stream. Fonts are installed
//! here (egui 0.38 ships none by default).

use std::sync::Arc;

use winit::window::Window;

use crate::game::egui_painter::EguiPainter;

/// The egui context with its winit input state and wgpu painter.
pub struct EguiLayer {
    /// The context the UI code draws with.
    pub ctx: egui::Context,
    state: egui_winit::State,
    painter: Option<EguiPainter>,
    output: Option<egui::FullOutput>,
}

impl EguiLayer {
    /// A layer for `window`, styled for the product.
    pub fn new(window: &Window) -> Self {
        let ctx = egui::Context::default();
        install_fonts(&ctx);
        crate::game::hud::style(&ctx);
        let state = egui_winit::State::new(
            ctx.clone(),
            egui::ViewportId::ROOT,
            window,
            Some(window.scale_factor() as f32),
            None,
            Some(8192),
        );
        Self {
            ctx,
            state,
            painter: None,
            output: None,
        }
    }

    /// Passes a window event to egui; true when egui used it (a click on a
    /// button, typing in a field), so the game should not act on it too.
    pub fn on_window_event(&mut self, window: &Window, event: &winit::event::WindowEvent) -> bool {
        self.state.on_window_event(window, event).consumed
    }

    /// Runs the UI code for this frame; the output is painted by the next
    /// [`Self::paint`].
    pub fn run(&mut self, window: &Window, ui: impl FnMut(&egui::Context)) {
        let input = self.state.take_egui_input(window);
        let mut output = self.ctx.run_pass(input, ui);
        // A frame that was never painted (a skipped present) still owes
        // its texture changes to the painter.
        if let Some(unpainted) = self.output.take() {
            let mut deltas = unpainted.textures_delta;
            deltas.append(std::mem::take(&mut output.textures_delta));
            output.textures_delta = deltas;
        }
        self.state
            .handle_platform_output(window, output.platform_output.clone());
        self.output = Some(output);
    }

    /// Whether egui wants the keyboard (a text field has focus).
    pub fn wants_keyboard(&self) -> bool {
        self.ctx.egui_wants_keyboard_input()
    }

    /// Paints the last UI output over `view` (the renderer's overlay).
    pub fn paint(
        &mut self,
        (device, queue, encoder): (&wgpu::Device, &wgpu::Queue, &mut wgpu::CommandEncoder),
        view: &wgpu::TextureView,
        format: wgpu::TextureFormat,
        (width, height): (u32, u32),
    ) {
        let Some(mut output) = self.output.take() else {
            return;
        };
        let mut deltas = std::mem::take(&mut output.textures_delta);
        if self.painter.as_ref().is_none_or(|p| p.format() != format) {
            self.painter = Some(EguiPainter::new(device, format));
        }
        let Some(painter) = self.painter.as_mut() else {
            return;
        };
        let pixels_per_point = output.pixels_per_point;
        let primitives = self.ctx.tessellate(output.shapes, pixels_per_point);
        for (id, image_deltas) in &deltas.set {
            for delta in image_deltas {
                painter.update_texture(device, queue, *id, delta);
            }
        }
        painter.paint(
            (device, queue, encoder),
            view,
            (width, height),
            pixels_per_point,
            &primitives,
        );
        for id in &deltas.free {
            painter.free_texture(id);
        }
        deltas.clear();
    }
}

/// Ubuntu Light for text and Hack for numbers, from egui's own default set
/// (the 0.37 package: 0.38's is missing from the registry).
pub(crate) fn install_fonts(ctx: &egui::Context) {
    let mut fonts = egui::FontDefinitions::empty();
    let mut add = |name: &str, data: &'static [u8]| {
        fonts
            .font_data
            .insert(name.to_owned(), Arc::new(egui::FontData::from_static(data)));
    };
    add("ubuntu", epaint_default_fonts::UBUNTU_LIGHT);
    add("hack", epaint_default_fonts::HACK_REGULAR);
    add("emoji", epaint_default_fonts::NOTO_EMOJI_REGULAR);
    add("icons", epaint_default_fonts::EMOJI_ICON);
    fonts.families.insert(
        egui::FontFamily::Proportional,
        vec!["ubuntu".into(), "emoji".into(), "icons".into()],
    );
    fonts.families.insert(
        egui::FontFamily::Monospace,
        vec!["hack".into(), "ubuntu".into(), "emoji".into()],
    );
    ctx.set_fonts(fonts);
}
