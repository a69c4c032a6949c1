//! What the GPU test files share: whether an adapter is there, and scenes from TOML text.

use sph_core::Scene;
use sph_core::scene::{SceneSource, load::SourceFormat};

/// Whether a GPU adapter exists; without one the test says so and passes, unless
/// `SPHRS_REQUIRE_GPU=1` (as in CI), which makes a missing adapter a failure.
pub fn gpu_available() -> bool {
    match sph_gpu::GpuContext::new() {
        Ok(_) => true,
        Err(e) if std::env::var("SPHRS_REQUIRE_GPU").is_ok_and(|v| v == "1") => panic!("SPHRS_REQUIRE_GPU=1: {e}"),
        Err(e) => {
            eprintln!("skipped: {e}");
            false
        }
    }
}

/// The scene of a TOML text, validated.
pub fn scene(text: &str) -> Scene {
    SceneSource::from_text("test.toml", SourceFormat::Toml, text).load(&[]).expect("a valid scene").0
}
