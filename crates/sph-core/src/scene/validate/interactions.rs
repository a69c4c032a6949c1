//! `[[interaction]]`: the pairwise coefficients between phases (the paper's §3–4.1,
//! docs/interaction.md), each pair given once and by one kind of value that fits it.

use super::{Issue, Segment, Warning, key};
use crate::scene::{InteractionSpec, PhaseKind, Scene};
use std::collections::HashMap;

/// `[[interaction]]` entries: known phases, one value of a kind that fits the pair, no pair
/// twice, and a contact angle only where the fluid has its own cohesion to be relative to.
pub(super) fn check_interactions(scene: &Scene, kinds: &HashMap<&str, PhaseKind>, issues: &mut Vec<Issue>) {
    let mut seen: HashMap<(String, String), usize> = HashMap::new();
    for i in 0..scene.interactions.len() {
        check_interaction(scene, i, kinds, &mut seen, issues);
    }
}

/// `interaction[i]`; `seen` holds the pairs of the entries before it. Stops at the first
/// problem that leaves the rest meaningless (no pair, an unknown phase, two solids, no single
/// value).
fn check_interaction(
    scene: &Scene,
    i: usize,
    kinds: &HashMap<&str, PhaseKind>,
    seen: &mut HashMap<(String, String), usize>,
    issues: &mut Vec<Issue>,
) {
    let e = &scene.interactions[i];
    let at = |k: &str| vec![key("interaction"), Segment::Index(i), key(k)];
    let mut bad = |k: &str, message: String| issues.push(Issue { path: at(k), message });
    if e.phases.len() != 2 {
        bad(
            "phases",
            format!(
                "must name exactly two phases (the same one twice for a phase with itself), got {}",
                e.phases.len()
            ),
        );
        return;
    }
    let (a, b) = (e.phases[0].as_str(), e.phases[1].as_str());
    let (Some(&ka), Some(&kb)) = (kinds.get(a), kinds.get(b)) else {
        let unknown = if kinds.contains_key(a) { b } else { a };
        let names: Vec<&str> = scene.phases.iter().map(|p| p.name.as_str()).collect();
        bad("phases", format!("unknown phase \"{unknown}\"; the scene defines {names:?}"));
        return;
    };
    let pair = if a <= b { (a.to_owned(), b.to_owned()) } else { (b.to_owned(), a.to_owned()) };
    if let Some(first) = seen.insert(pair, i) {
        bad("phases", format!("the pair {a}–{b} is already given by interaction[{first}]; give each pair once"));
    }
    if ka == PhaseKind::Solid && kb == PhaseKind::Solid {
        bad("phases", format!("{a}–{b} are both solids: static boundary particles exert no force on each other"));
        return;
    }
    let given = [e.c.is_some(), e.contact_angle_deg.is_some(), e.surface_tension.is_some()];
    if given.iter().filter(|g| **g).count() != 1 {
        bad("c", "give exactly one of `c` (the coefficient), `contact_angle_deg` (fluid–solid) or `surface_tension` (N/m, a fluid with itself)".into());
        return;
    }
    check_value(scene, e, (a, ka), (b, kb), &mut bad);
}

/// The one value of an entry whose phases are known: a finite `c`, a positive
/// `surface_tension` for a fluid with itself, or a `contact_angle_deg` within [0, 180] for a
/// fluid–solid pair whose fluid is self-cohesive.
fn check_value(
    scene: &Scene,
    e: &InteractionSpec,
    (a, ka): (&str, PhaseKind),
    (b, kb): (&str, PhaseKind),
    bad: &mut impl FnMut(&str, String),
) {
    let self_cohesive = |fluid: &str| {
        scene
            .interactions
            .iter()
            .any(|e| e.names(fluid, fluid) && (e.c.is_some_and(|c| c != 0.0) || e.surface_tension.is_some()))
    };
    if let Some(c) = e.c
        && !c.is_finite()
    {
        bad("c", format!("must be a finite coefficient (negative = cohesive), got {c}"));
    }
    if let Some(gamma) = e.surface_tension {
        if a != b {
            bad("surface_tension", format!("is for a fluid with itself; for {a}–{b} give `c` or `contact_angle_deg`"));
        } else if !(gamma.is_finite() && gamma > 0.0) {
            bad("surface_tension", format!("must be a positive surface tension in N/m (water: 0.0728), got {gamma}"));
        }
    }
    if let Some(theta) = e.contact_angle_deg {
        let fluid = match (ka, kb) {
            (PhaseKind::Fluid, PhaseKind::Solid) => Some(a),
            (PhaseKind::Solid, PhaseKind::Fluid) => Some(b),
            _ => None,
        };
        match fluid {
            None => bad("contact_angle_deg", format!("is for a fluid–solid pair; {a}–{b} needs `c`")),
            Some(_) if !(theta.is_finite() && (0.0..=180.0).contains(&theta)) => {
                bad("contact_angle_deg", format!("must be an angle within [0, 180] degrees, got {theta}"))
            }
            Some(f) if !self_cohesive(f) => bad(
                "contact_angle_deg",
                format!(
                    "a contact angle is relative to the fluid's own cohesion: add an [[interaction]] for {f}–{f} with a non-zero `c` or a `surface_tension`"
                ),
            ),
            _ => {}
        }
    }
}

/// Once an `[[interaction]]` is given, a fluid pair left out is more likely forgotten than
/// meant to be 0.
pub(super) fn warn_unset_pairs(scene: &Scene, warnings: &mut Vec<Warning>) {
    if !scene.interactions.is_empty() {
        let unset = unset_fluid_pairs(scene);
        if !unset.is_empty() {
            warnings.push(Warning(format!(
                "no [[interaction]] for {}: these pairs do not interact (c = 0)",
                unset.join(", ")
            )));
        }
    }
}

/// Pairs involving a fluid that no `[[interaction]]` names, as "a–b".
fn unset_fluid_pairs(scene: &Scene) -> Vec<String> {
    let named = |a: &str, b: &str| scene.interactions.iter().any(|e| e.names(a, b));
    let phases = &scene.phases;
    let mut unset = Vec::new();
    for (i, p) in phases.iter().enumerate() {
        for q in &phases[i..] {
            let involves_fluid = p.kind == PhaseKind::Fluid || q.kind == PhaseKind::Fluid;
            if involves_fluid && !named(&p.name, &q.name) {
                unset.push(format!("{}–{}", p.name, q.name));
            }
        }
    }
    unset
}
