//! The paper's Fig. 10: a cluster of soap bubbles settles, one pops and the rest rearrange
//! (scenes/popping_bubbles.toml). `cargo run --release --example popping_bubbles`.

fn main() -> std::process::ExitCode {
    // Four bubbles of radius 6Δx (3.6k particles) by default; the scene file says how to grow
    // the cluster towards the paper's 41k.
    sphrs::runner::example_main("popping_bubbles", &[])
}
