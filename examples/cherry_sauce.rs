//! The paper's Fig. 13: a stream of cherry sauce runs over a ball and sticks to it
//! (scenes/cherry_sauce.toml, the ball an OBJ mesh). `cargo run --release --example
//! cherry_sauce [-- --full]`.

fn main() -> std::process::ExitCode {
    // The reduced size and why: sphrs::paper::PAPER_SCENES.
    sphrs::runner::example_main("cherry_sauce")
}
