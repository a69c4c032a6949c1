//! The paper's Fig. 10: a cluster of soap bubbles settles, one pops and the rest rearrange
//! (scenes/popping_bubbles.toml). `cargo run --release --example popping_bubbles`.

fn main() -> std::process::ExitCode {
    // The reduced size and why: sphrs::paper::PAPER_SCENES.
    sphrs::runner::example_main("popping_bubbles")
}
