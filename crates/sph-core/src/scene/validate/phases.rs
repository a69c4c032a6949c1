//! `[[phase]]`: unique names and physical material values, and the name → kind table through
//! which the other sections' phase references are checked.

use super::{Issue, Segment, key, positive};
use crate::scene::{PhaseKind, Scene};
use std::collections::HashMap;

/// The phases a scene defines, for the sections that name them.
pub(super) struct Phases<'a> {
    /// Each defined name's kind (a name given twice: the later entry's).
    pub(super) kinds: HashMap<&'a str, PhaseKind>,
    /// Every name as written, in file order, to list in an unknown-phase message.
    names: Vec<&'a str>,
}

impl Phases<'_> {
    /// `name`, at `path`, must be a defined phase of kind `want`.
    pub(super) fn check_ref(&self, path: Vec<Segment>, name: &str, want: PhaseKind, issues: &mut Vec<Issue>) {
        match self.kinds.get(name) {
            None => issues
                .push(Issue { path, message: format!("unknown phase \"{name}\"; the scene defines {:?}", self.names) }),
            Some(k) if *k != want => issues.push(Issue {
                path,
                message: format!("phase \"{name}\" is a {k:?} phase; a {want:?} phase is needed here"),
            }),
            _ => {}
        }
    }
}

/// `[[phase]]` entries: a unique, non-empty name, a positive density, a viscosity ≥ 0 and a
/// colour within [0, 1]. Returns the phases for the references checked after it.
pub(super) fn check_phases<'a>(scene: &'a Scene, issues: &mut Vec<Issue>) -> Phases<'a> {
    let mut bad = |path: Vec<Segment>, message: String| issues.push(Issue { path, message });
    let mut kinds: HashMap<&str, PhaseKind> = HashMap::new();
    for (i, p) in scene.phases.iter().enumerate() {
        let at = |k: &str| vec![key("phase"), Segment::Index(i), key(k)];
        if p.name.is_empty() {
            bad(at("name"), "must not be empty".into());
        } else if kinds.insert(&p.name, p.kind).is_some() {
            bad(at("name"), format!("phase \"{}\" is defined twice; names must be unique", p.name));
        }
        if !positive(p.rest_density) {
            bad(at("rest_density"), format!("must be a positive density in kg/m³, got {}", p.rest_density));
        }
        if !(p.viscosity.is_finite() && p.viscosity >= 0.0) {
            bad(at("viscosity"), format!("must be a kinematic viscosity ≥ 0 in m²/s, got {}", p.viscosity));
        }
        if p.color.iter().any(|c| !(0.0..=1.0).contains(c)) {
            bad(at("color"), "must be three numbers within [0, 1]".into());
        }
    }
    let names = scene.phases.iter().map(|p| p.name.as_str()).collect();
    Phases { kinds, names }
}
