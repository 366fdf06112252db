//! Validated spall schedule types: which facets die, and when.

use std::fmt;

use serde::Serialize;

/// The two coincident facet sets of the process surface.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub enum FacetSet {
    /// High-stress crushable foam (hard-zone ice, with M2).
    M1,
    /// Low-stress crushable foam (crushed ice).
    M2,
}

impl fmt::Display for FacetSet {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            FacetSet::M1 => "M1",
            FacetSet::M2 => "M2",
        })
    }
}

/// One facet: a set, a layer (1 = top) and a quadrant (0..=3 round the base).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct FacetRef {
    pub set: FacetSet,
    /// Layer, counted from 1 at the top of the process surface.
    pub layer: usize,
    /// Quadrant 0..=3, going round the base.
    pub quadrant: usize,
}

impl fmt::Display for FacetRef {
    /// The report's facet label, e.g. `M1 L1 Q0`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} L{} Q{}", self.set, self.layer, self.quadrant)
    }
}

/// When a spall event fires.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum SpallTrigger {
    /// At this simulated time, s (`time = 0.0`: dead from the start).
    Time(f64),
    /// When the penetration first reaches this depth, m.
    Depth(f64),
}

/// One spall: at its trigger, every listed facet stops interacting within one step.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpallEvent {
    pub trigger: SpallTrigger,
    /// The facets that die (non-empty, no facet twice in the whole schedule).
    pub kill: Vec<FacetRef>,
}

/// How stage 3 of the plan triggers its scheduled spalls.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum PlanTrigger {
    /// At the scheduled penetration depths (default).
    Depth,
    /// At the times the stage-2-bounded schedule predicts.
    Time,
}

/// Settings of the three-stage plan (`icecrush-impact plan`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanSpec {
    /// Number of spall events in stage 3 (>= 1; default 6).
    pub count: usize,
    /// Where between the stage-1 and stage-2 bounds to aim, in (0, 1); default 0.5.
    pub target_fraction: f64,
    /// Trigger of the stage-3 events; default depth.
    pub trigger: PlanTrigger,
    /// Extra stage-3 passes that move the scheduled depths towards the reached ones;
    /// default 0 (one stage-3 run).
    pub iterate: usize,
    /// Stop iterating when scheduled and actual spall depths differ by less than this,
    /// m; default a tenth of the layer thickness.
    pub tolerance_m: f64,
}
