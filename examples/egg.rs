//! The paper's Fig. 1: an egg shell cracks open and the white and the yolk flow onto a plate
//! (scenes/egg.toml). `cargo run --release --example egg [-- --full]`.

fn main() -> std::process::ExitCode {
    // The reduced size and why: sphrs::paper::PAPER_SCENES.
    sphrs::runner::example_main("egg")
}
