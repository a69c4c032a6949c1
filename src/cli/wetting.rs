//! `sphrs wetting`: the contact angle each wetting relation predicts for every fluid on every
//! solid of a scene, alone and surrounded by each other fluid (Eqs. 6–10; docs/interaction.md).

use super::SceneArgs;
use sph_core::calibration::wetting::{WettingError, WettingRelation};

#[derive(clap::Args, Debug)]
pub struct WettingArgs {
    #[command(flatten)]
    scene: SceneArgs,
}

pub fn wetting(args: WettingArgs) -> Result<(), String> {
    let (sim, _) = args.scene.simulation()?;
    let phases = sim.phases();
    let predictions = sim.coefficients().contact_angles(phases);
    if predictions.is_empty() {
        outln!("the scene has no fluid–solid pair: no contact angle to predict");
        return Ok(());
    }
    let in_use = sim.scene().simulation.effective_wetting_relation();
    outln!(
        "contact angle through the fluid; `{}` (*) is the relation contact_angle_deg entries use (simulation.wetting_relation)",
        in_use.name()
    );
    // The measured column is the curve of the scene's boundary.
    let measured = sim.coefficients().measured_relation();
    let names = WettingRelation::ALL.map(|r| if r == WettingRelation::Measured { measured.name() } else { r.name() });
    outln!("{:<36} {:>34} {:>34} {:>34}", "fluid on solid (surrounded by)", names[0], names[1], names[2]);
    let any_three_phase = predictions.iter().any(|p| p.surrounding.is_some());
    for p in predictions {
        let around = p.surrounding.map_or("nothing".to_owned(), |a| phases.get(a).name.clone());
        let case = format!("{} on {} ({around})", phases.get(p.fluid).name, phases.get(p.solid).name);
        let cells: Vec<String> = WettingRelation::ALL
            .iter()
            .zip(&p.angles)
            .map(|(r, a)| {
                match a {
                    Ok(angle) if *r == in_use || (*r == WettingRelation::Measured && measured == in_use) => {
                        format!("{angle:.1} *")
                    }
                    Ok(angle) => format!("{angle:.1}"),
                    // Explained once below the table: they would not fit a column.
                    Err(WettingError::NotCalibrated) => "not measured (1)".into(),
                    Err(WettingError::OtherConditions(_)) => "not measured (2)".into(),
                    Err(e) => format!("undefined: {e}"),
                }
            })
            .collect();
        outln!("{case:<36} {:>34} {:>34} {:>34}", cells[0], cells[1], cells[2]);
    }
    if any_three_phase {
        outln!("(1) {}", WettingError::NotCalibrated);
    }
    let simulation = &sim.scene().simulation;
    if let Err(why) = simulation.measured_relation().1.check(&simulation.interaction_setup()) {
        outln!("(2) {why}");
    }
    Ok(())
}
