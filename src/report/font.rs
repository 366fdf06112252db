//! The embedded plot font. plotters is built without system-font support, so
//! every text it draws uses this DejaVu Sans, registered once as `sans-serif`.

use super::error::ReportError;
use plotters::style::{register_font, FontStyle};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Once;

/// DejaVu Sans (Bitstream Vera licence, see `assets/DejaVuSans-LICENSE.txt`).
static FONT_BYTES: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// The family name the plots use.
pub const FONT_FAMILY: &str = "sans-serif";

static REGISTER: Once = Once::new();
static REGISTERED: AtomicBool = AtomicBool::new(false);

/// Registers the embedded font with plotters (once per process; later calls are free).
pub fn ensure_font() -> Result<(), ReportError> {
    REGISTER.call_once(|| {
        if register_font(FONT_FAMILY, FontStyle::Normal, FONT_BYTES).is_ok() {
            REGISTERED.store(true, Ordering::Release);
        }
    });
    if REGISTERED.load(Ordering::Acquire) {
        Ok(())
    } else {
        Err(ReportError::Font {
            message: "plotters rejected the font data".into(),
        })
    }
}
