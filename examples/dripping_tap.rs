//! The paper's Fig. 8: drops pinch off a tap (scenes/dripping_tap.toml).
//! `cargo run --release --example dripping_tap`.

fn main() -> std::process::ExitCode {
    // The paper's size is already small (0–7k particles: only the water in the nozzle and in
    // flight is simulated), so the default run is the scene as written.
    sphrs::runner::example_main("dripping_tap", &[])
}
