//! The paper's Fig. 13: a stream of cherry sauce runs over a ball and sticks to it
//! (scenes/cherry_sauce.toml, the ball an OBJ mesh). `cargo run --release --example
//! cherry_sauce [-- --full]`.

fn main() -> std::process::ExitCode {
    // Δx = 8 mm: about 2.5× fewer particles than the paper's 10k–40k.
    sphrs::runner::example_main("cherry_sauce", &["simulation.particle_spacing=0.008"])
}
