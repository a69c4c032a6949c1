//! The paper's Fig. 8: drops pinch off a tap (scenes/dripping_tap.toml).
//! `cargo run --release --example dripping_tap`.

fn main() -> std::process::ExitCode {
    // The reduced size and why: sphrs::paper::PAPER_SCENES.
    sphrs::runner::example_main("dripping_tap")
}
