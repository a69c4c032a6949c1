//! The paper's Fig. 12: a drop falls into a pool and splashes into a crown
//! (scenes/water_crown.toml). `cargo run --release --example water_crown [-- --full]`.

fn main() -> std::process::ExitCode {
    // Δx = 9 mm: about a third of the paper's particle count, minutes on two cores.
    sphrs::runner::example_main("water_crown", &["simulation.particle_spacing=0.009"])
}
