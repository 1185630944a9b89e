//! Frames put on an X11 window through a shared-memory image (MIT-SHM):
//! the renderer's `FrameSink` for CPU adapters. Lavapipe's own X11
//! swapchain uses shared memory only where the server has DRI3 too; on
//! servers without it (Xvfb, Xvnc and other remote desktops, a classroom
//! VM) it sends every frame down the socket, 15–20 ms a frame at
//! 1280×720, where this costs about one (docs/performance.md).
//!
//! One segment the size of the frame, reused; each frame is copied in,
//! put, and waited for (the server has copied it out once the put is
//! acknowledged), so the segment is never written while the server reads.

use roview_render::FrameSink;
use x11rb::connection::{Connection, RequestConnection};
use x11rb::protocol::shm::ConnectionExt as _;
use x11rb::protocol::xproto::{self, ConnectionExt as _};
use x11rb::rust_connection::RustConnection;

/// The largest frame the segment is made for, bytes (8K at 4 bytes a
/// pixel): a bigger window is refused, not allocated.
const MAX_SEGMENT_BYTES: usize = 7680 * 4320 * 4;

/// An X11 window shown through a shared-memory segment.
pub struct ShmWindow {
    conn: RustConnection,
    window: xproto::Window,
    gc: xproto::Gcontext,
    depth: u8,
    segment: Option<Segment>,
}

/// A System V shared-memory segment attached here and on the server.
struct Segment {
    xid: u32,
    addr: *mut u8,
    bytes: usize,
}

impl ShmWindow {
    /// Opens a second connection to `display` (`None`: `DISPLAY`) for
    /// `window`. Fails (and the caller keeps the swapchain) where the
    /// server has no MIT-SHM, the connection is remote, or the window's
    /// pixels are not 32-bit little-endian TrueColor.
    pub fn open(display: Option<&str>, window: u32) -> Result<Self, String> {
        let (conn, _) = RustConnection::connect(display).map_err(|e| e.to_string())?;
        if conn
            .extension_information(x11rb::protocol::shm::X11_EXTENSION_NAME)
            .map_err(|e| e.to_string())?
            .is_none()
        {
            return Err("the X server has no MIT-SHM".into());
        }
        let geometry = conn
            .get_geometry(window)
            .map_err(|e| e.to_string())?
            .reply()
            .map_err(|e| e.to_string())?;
        let setup = conn.setup();
        let bpp = setup
            .pixmap_formats
            .iter()
            .find(|f| f.depth == geometry.depth)
            .map(|f| f.bits_per_pixel);
        if geometry.depth != 24
            || bpp != Some(32)
            || setup.image_byte_order != xproto::ImageOrder::LSB_FIRST
        {
            return Err(format!(
                "the window's pixels are depth {} at {bpp:?} bits, not 32-bit BGRX",
                geometry.depth
            ));
        }
        let gc = conn.generate_id().map_err(|e| e.to_string())?;
        conn.create_gc(
            gc,
            window,
            &xproto::CreateGCAux::new().graphics_exposures(0),
        )
        .map_err(|e| e.to_string())?
        .check()
        .map_err(|e| e.to_string())?;
        Ok(Self {
            conn,
            window,
            gc,
            depth: geometry.depth,
            segment: None,
        })
    }

    /// The segment for `bytes`, made (and the old one let go) when the
    /// frame's size changed.
    fn segment(&mut self, bytes: usize) -> Result<&Segment, String> {
        if bytes > MAX_SEGMENT_BYTES {
            return Err(format!(
                "a {bytes}-byte frame is over the {MAX_SEGMENT_BYTES}-byte bound"
            ));
        }
        if self.segment.as_ref().is_some_and(|s| s.bytes != bytes) {
            self.release();
        }
        if self.segment.is_none() {
            self.segment = Some(self.attach(bytes)?);
        }
        self.segment.as_ref().ok_or_else(|| "no segment".into())
    }

    fn attach(&self, bytes: usize) -> Result<Segment, String> {
        // SAFETY: plain System V calls; the address is checked before use
        // and the id marked for removal once both sides have attached, so
        // the kernel frees it when the last detaches (a killed game
        // leaks nothing).
        let id = unsafe { libc::shmget(libc::IPC_PRIVATE, bytes, libc::IPC_CREAT | 0o600) };
        if id < 0 {
            return Err(format!("shmget: {}", std::io::Error::last_os_error()));
        }
        let addr = unsafe { libc::shmat(id, std::ptr::null(), 0) };
        if addr as isize == -1 {
            let e = std::io::Error::last_os_error();
            unsafe { libc::shmctl(id, libc::IPC_RMID, std::ptr::null_mut()) };
            return Err(format!("shmat: {e}"));
        }
        let attached = self
            .conn
            .generate_id()
            .map_err(|e| e.to_string())
            .and_then(|xid| {
                self.conn
                    .shm_attach(xid, id as u32, true)
                    .map_err(|e| e.to_string())?
                    .check()
                    .map_err(|e| e.to_string())
                    .map(|()| xid)
            });
        unsafe { libc::shmctl(id, libc::IPC_RMID, std::ptr::null_mut()) };
        match attached {
            Ok(xid) => Ok(Segment {
                xid,
                addr: addr.cast(),
                bytes,
            }),
            Err(e) => {
                unsafe { libc::shmdt(addr) };
                Err(format!("the X server cannot attach the segment: {e}"))
            }
        }
    }

    fn release(&mut self) {
        if let Some(s) = self.segment.take() {
            let _ = self.conn.shm_detach(s.xid).map(|c| c.check());
            // SAFETY: the address came from shmat and is detached once.
            unsafe { libc::shmdt(s.addr.cast()) };
        }
    }
}

impl FrameSink for ShmWindow {
    fn show(&mut self, bgra: &[u8], stride_px: u32, (w, h): (u32, u32)) -> Result<(), String> {
        let to16 = |d: u32| u16::try_from(d).map_err(|_| format!("{d} px is over X's 65535"));
        let (stride, height, width) = (to16(stride_px)?, to16(h)?, to16(w)?);
        let bytes = stride_px as usize * h as usize * 4;
        if bgra.len() < bytes {
            return Err(format!("{} bytes for a {bytes}-byte frame", bgra.len()));
        }
        let (window, gc, depth) = (self.window, self.gc, self.depth);
        let segment = self.segment(bytes)?;
        // SAFETY: the segment holds `bytes` and the server is done with
        // it (the last put was acknowledged before this one).
        unsafe { std::ptr::copy_nonoverlapping(bgra.as_ptr(), segment.addr, bytes) };
        let xid = segment.xid;
        self.conn
            .shm_put_image(
                window,
                gc,
                stride,
                height,
                0,
                0,
                width,
                height,
                0,
                0,
                depth,
                xproto::ImageFormat::Z_PIXMAP.into(),
                false,
                xid,
                0,
            )
            .map_err(|e| e.to_string())?
            .check()
            .map_err(|e| format!("the X server refused the frame: {e}"))
    }
}

impl Drop for ShmWindow {
    fn drop(&mut self) {
        self.release();
        let _ = self.conn.free_gc(self.gc);
        let _ = self.conn.flush();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::process::{Child, Command, Stdio};

    /// A virtual X server of its own for the test (none: skipped).
    struct Xvfb {
        child: Child,
        display: String,
    }

    impl Xvfb {
        fn start() -> Option<Self> {
            for k in 0..20 {
                let n = 300 + (std::process::id() + k * 7) % 600;
                // A display another server holds (its lock file) would
                // answer in our server's place, or reset as it goes.
                if std::path::Path::new(&format!("/tmp/.X{n}-lock")).exists() {
                    continue;
                }
                let display = format!(":{n}");
                let child = Command::new("Xvfb")
                    .args([
                        display.as_str(),
                        "-screen",
                        "0",
                        "64x64x24",
                        "-nolisten",
                        "tcp",
                        // Without it the server resets when the probe's
                        // connection closes, and the test's own connection
                        // can meet the reset.
                        "-noreset",
                    ])
                    .stdout(Stdio::null())
                    .stderr(Stdio::null())
                    .spawn()
                    .ok()?;
                let mut server = Self { child, display };
                for _ in 0..50 {
                    // Ours only while our child still runs (it exits when
                    // the display turns out to be taken).
                    if RustConnection::connect(Some(&server.display)).is_ok()
                        && server.child.try_wait().ok().flatten().is_none()
                    {
                        return Some(server);
                    }
                    if server.child.try_wait().ok().flatten().is_some() {
                        break;
                    }
                    std::thread::sleep(std::time::Duration::from_millis(100));
                }
                let _ = server.child.kill();
            }
            None
        }
    }

    impl Drop for Xvfb {
        fn drop(&mut self) {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }

    #[test]
    fn a_frame_put_through_shared_memory_is_what_the_window_holds() {
        let Some(server) = Xvfb::start() else {
            eprintln!("skipped: no Xvfb");
            return;
        };
        let (conn, screen) = RustConnection::connect(Some(&server.display)).unwrap();
        let root = conn.setup().roots[screen].clone();
        let (w, h, stride) = (37u32, 5u32, 40u32);
        let window = conn.generate_id().unwrap();
        conn.create_window(
            root.root_depth,
            window,
            root.root,
            0,
            0,
            w as u16,
            h as u16,
            0,
            xproto::WindowClass::INPUT_OUTPUT,
            0,
            &xproto::CreateWindowAux::new(),
        )
        .unwrap();
        conn.map_window(window).unwrap().check().unwrap();
        let mut sink = ShmWindow::open(Some(&server.display), window).unwrap();
        // BGRA rows `stride` apart; the padding past the picture is junk.
        let px = |x: u32, y: u32| [(x * 5) as u8, (y * 40 + 3) as u8, (x + 7 * y) as u8];
        let mut rows = vec![0xEEu8; (stride * h * 4) as usize];
        for y in 0..h {
            for x in 0..w {
                let i = ((y * stride + x) * 4) as usize;
                rows[i..i + 3].copy_from_slice(&px(x, y));
                rows[i + 3] = 255;
            }
        }
        sink.show(&rows, stride, (w, h)).unwrap();
        let image = conn
            .get_image(
                xproto::ImageFormat::Z_PIXMAP,
                window,
                0,
                0,
                w as u16,
                h as u16,
                !0,
            )
            .unwrap()
            .reply()
            .unwrap();
        for y in 0..h {
            for x in 0..w {
                let i = ((y * w + x) * 4) as usize;
                assert_eq!(image.data[i..i + 3], px(x, y), "pixel ({x}, {y})");
            }
        }
        // A short buffer or an oversized frame is refused, not read past.
        assert!(sink.show(&rows[..100], stride, (w, h)).is_err());
        assert!(sink.show(&rows, 70_000, (w, h)).is_err());
    }
}
