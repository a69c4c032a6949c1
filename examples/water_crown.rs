//! The paper's Fig. 12: a drop falls into a pool and splashes into a crown
//! (scenes/water_crown.toml). `cargo run --release --example water_crown [-- --full]`.

fn main() -> std::process::ExitCode {
    // The reduced size and why: sphrs::paper::PAPER_SCENES.
    sphrs::runner::example_main("water_crown")
}
