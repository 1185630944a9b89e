//! Opening a window with the renderer on it: shared by the game and
//! `roview view`.

use std::sync::Arc;

use roview_render::{FrameSink, WindowRenderer};
use winit::event_loop::ActiveEventLoop;
use winit::window::{Window, WindowAttributes};

use crate::app_error::AppError;

/// Opens a window with `attributes` and sets the renderer up on its
/// surface at the size the window really got.
pub fn open(
    event_loop: &ActiveEventLoop,
    attributes: WindowAttributes,
) -> Result<(Arc<Window>, WindowRenderer), AppError> {
    let window = event_loop
        .create_window(attributes)
        .map(Arc::new)
        .map_err(|e| AppError::Window(format!("cannot open a window: {e}")))?;
    let size = window.inner_size();
    let x11_window = x11_window_id(&window);
    let renderer =
        WindowRenderer::with_pixel_sink(window.clone(), size.width, size.height, || {
            pixel_sink(x11_window)
        })?;
    tracing::info!(
        "window {}×{} on {} ({:?}, {})",
        size.width,
        size.height,
        renderer.renderer.adapter_name,
        renderer.format(),
        if renderer.presents_pixels() {
            "shown through shared memory"
        } else {
            "swapchain"
        }
    );
    Ok((window, renderer))
}

/// The X11 window behind `window`, if it is one.
fn x11_window_id(window: &Window) -> Option<u32> {
    use winit::raw_window_handle::{HasWindowHandle, RawWindowHandle};
    match window.window_handle().ok()?.as_raw() {
        RawWindowHandle::Xlib(h) => u32::try_from(h.window).ok(),
        RawWindowHandle::Xcb(h) => Some(h.window.get()),
        _ => None,
    }
}

/// For a CPU adapter on X11: the window's shared-memory image, unless
/// `ROVIEW_PRESENT=swapchain` asks for the driver's own swapchain (for
/// comparing the two) or the server cannot take it.
fn pixel_sink(x11_window: Option<u32>) -> Option<Box<dyn FrameSink>> {
    if std::env::var("ROVIEW_PRESENT").is_ok_and(|v| v == "swapchain") {
        return None;
    }
    match crate::x11_pixels::ShmWindow::open(None, x11_window?) {
        Ok(sink) => Some(Box::new(sink)),
        Err(e) => {
            tracing::info!("frames go through the swapchain: {e}");
            None
        }
    }
}
