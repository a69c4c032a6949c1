//! The paper's Fig. 1: an egg shell cracks open and the white and the yolk flow onto a plate
//! (scenes/egg.toml). `cargo run --release --example egg [-- --full]`.

fn main() -> std::process::ExitCode {
    // Δx = 2.5 mm (twice the paper-size spacing): ~3.3k fluid and ~33k boundary particles, a
    // few minutes on two cores.
    sphrs::runner::example_main("egg", &["simulation.particle_spacing=0.0025"])
}
