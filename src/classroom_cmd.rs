//! `roview classroom`: one page showing up to eight trainees' runs at
//! once (each from its own simulator's stream), served until Ctrl-C.

use std::net::SocketAddr;
use std::time::Duration;

use roview_stream::Classroom;

use crate::app_error::AppError;
use crate::headless::Interrupt;

/// Serves the classroom of `trainees` on `bind` until SIGINT or SIGTERM.
pub fn run(bind: SocketAddr, trainees: &[String]) -> Result<(), AppError> {
    let interrupt = Interrupt::install();
    let classroom = Classroom::start(bind, trainees)?;
    // Scripts (and the tests) read this line for the address.
    crate::live::say(&format!("classroom at {}", classroom.url()));
    while interrupt.signal().is_none() {
        std::thread::sleep(Duration::from_millis(200));
    }
    Ok(())
}
