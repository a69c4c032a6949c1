fn main() {
    let args: Vec<String> = std::env::args().collect();
    let ov: Vec<sph_core::scene::Override> = args[2..].iter().map(|s| s.parse().unwrap()).collect();
    let mut sim = sph_core::Simulation::from_file(&args[1], &ov).unwrap_or_else(|e| panic!("{e}"));
    println!("{:?}", sim.info());
    for _ in 0..sim.frame_count() {
        match sim.advance_frame() {
            Ok(f) => println!("{:?} maxspeed {:.3}", f, sim.last_step().max_speed),
            Err(e) => {
                println!("{e}");
                break;
            }
        }
    }
}
