//! The paper's Fig. 9: air blown through a nozzle with a soap film on its surface pinches into
//! bubbles (scenes/blowing_bubbles.toml). `cargo run --release --example blowing_bubbles`.

fn main() -> std::process::ExitCode {
    // The reduced size and why: sphrs::paper::PAPER_SCENES.
    sphrs::runner::example_main("blowing_bubbles")
}
