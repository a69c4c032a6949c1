//! The paper's Fig. 11: water drops on strips of different adhesion bead or spread
//! (scenes/wetting.toml). `cargo run --release --example wetting`.

fn main() -> std::process::ExitCode {
    // 11k fluid + 15k boundary particles, near the paper's 9k: the scene as written.
    sphrs::runner::example_main("wetting", &[])
}
