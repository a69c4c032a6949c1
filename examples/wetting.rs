//! The paper's Fig. 11: water drops on strips of different adhesion bead or spread
//! (scenes/wetting.toml). `cargo run --release --example wetting`.

fn main() -> std::process::ExitCode {
    // The reduced size and why: sphrs::paper::PAPER_SCENES.
    sphrs::runner::example_main("wetting")
}
