//! `sphrs wetting`: the contact angle each wetting relation predicts for every fluid on every
//! solid of a scene, alone and surrounded by each other fluid (SPEC §6.2).

use super::SceneArgs;
use sph_core::Simulation;
use sph_core::phase::wetting::WettingRelation;

#[derive(clap::Args, Debug)]
pub struct WettingArgs {
    #[command(flatten)]
    scene: SceneArgs,
}

pub fn wetting(args: WettingArgs) -> Result<(), String> {
    let sim = Simulation::new(args.scene.load()?).map_err(|e| e.to_string())?;
    let phases = sim.phases();
    let predictions = sim.coefficients().contact_angles(phases);
    if predictions.is_empty() {
        println!("the scene has no fluid–solid pair: no contact angle to predict");
        return Ok(());
    }
    let in_use = sim.scene().simulation.wetting_relation;
    println!(
        "contact angle through the fluid; `{}` is the relation contact_angle_deg entries use (simulation.wetting_relation)",
        in_use.name()
    );
    println!("{:<36} {:>34} {:>34}", "fluid on solid (surrounded by)", "vacuum", "paper");
    for p in predictions {
        let around = p.surrounding.map_or("nothing".to_owned(), |a| phases.get(a).name.clone());
        let case = format!("{} on {} ({around})", phases.get(p.fluid).name, phases.get(p.solid).name);
        let cells: Vec<String> = WettingRelation::ALL
            .iter()
            .zip(&p.angles)
            .map(|(r, a)| {
                let text = match a {
                    Ok(angle) => format!("{angle:.1}"),
                    Err(e) => format!("undefined: {e}"),
                };
                if *r == in_use { format!("{text} *") } else { text }
            })
            .collect();
        println!("{case:<36} {:>34} {:>34}", cells[0], cells[1]);
    }
    Ok(())
}
