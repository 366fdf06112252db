//! The facet pattern of scheduled spalls, generalising the paper's six-layer sequence.

use crate::geometry::{FacetId, FacetSet};

use super::{SpallEvent, SpallTrigger};

fn facet(set: FacetSet, layer: usize, quadrant: usize) -> FacetId {
    FacetId {
        set,
        layer,
        quadrant,
    }
}

/// The kill groups in the order they spall, for `layers` active layers:
/// 1. M1 of layer 1 in quadrants 0 and 1 (half the contact turns into crushed ice),
/// 2. M1 of layer 1 in quadrant 2, 3. M1 of layer 1 in quadrant 3 (all crushed ice),
/// 4. then, layer by layer `k = 2, 3, ...` and quadrant by quadrant, a chunk of hard ice of
///    layer `k` with the crushed ice of layer `k - 1` above it (M1 Lk Qq + M2 L(k-1) Qq).
///
/// For six layers the first six groups are the paper's sequence (icecrush.md). The last
/// layer's M2 never spalls, so there is always ice on the base.
pub fn paper_pattern(layers: usize) -> Vec<Vec<FacetId>> {
    let mut groups = Vec::new();
    if layers == 0 {
        return groups;
    }
    groups.push(vec![facet(FacetSet::M1, 1, 0), facet(FacetSet::M1, 1, 1)]);
    groups.push(vec![facet(FacetSet::M1, 1, 2)]);
    groups.push(vec![facet(FacetSet::M1, 1, 3)]);
    for k in 2..=layers {
        for q in 0..4 {
            groups.push(vec![
                facet(FacetSet::M1, k, q),
                facet(FacetSet::M2, k - 1, q),
            ]);
        }
    }
    groups
}

/// Depths of `count` events spread evenly over the penetration up to `target_m`:
/// `target * i / count`, i = 1..count.
pub fn even_depths(count: usize, target_m: f64) -> Vec<f64> {
    (1..=count)
        .map(|i| target_m * i as f64 / count as f64)
        .collect()
}

/// Events killing the first `triggers.len()` groups of `pattern` at those triggers.
pub fn events(pattern: &[Vec<FacetId>], triggers: &[SpallTrigger]) -> Vec<SpallEvent> {
    triggers
        .iter()
        .zip(pattern)
        .map(|(t, g)| SpallEvent {
            trigger: *t,
            kill: g.clone(),
        })
        .collect()
}

/// Events that kill every M1 facet from the start: the M2-only (all crushed ice) stage.
pub fn m2_only(layers: usize) -> Vec<SpallEvent> {
    let kill = (1..=layers)
        .flat_map(|l| (0..4).map(move |q| facet(FacetSet::M1, l, q)))
        .collect();
    vec![SpallEvent {
        trigger: SpallTrigger::Time(0.0),
        kill,
    }]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn six_layers_reproduce_the_paper_sequence() {
        let p = paper_pattern(6);
        assert_eq!(p.len(), 3 + 4 * 5);
        let names: Vec<String> = p[..6]
            .iter()
            .map(|g| {
                g.iter()
                    .map(|f| f.to_string())
                    .collect::<Vec<_>>()
                    .join(" + ")
            })
            .collect();
        assert_eq!(
            names,
            vec![
                "M1 L1 Q0 + M1 L1 Q1",
                "M1 L1 Q2",
                "M1 L1 Q3",
                "M1 L2 Q0 + M2 L1 Q0",
                "M1 L2 Q1 + M2 L1 Q1",
                "M1 L2 Q2 + M2 L1 Q2",
            ]
        );
    }

    #[test]
    fn depths_are_even_up_to_the_target() {
        let d = even_depths(4, 0.2);
        assert_eq!(d.len(), 4);
        for (i, v) in d.iter().enumerate() {
            assert!((v - 0.05 * (i + 1) as f64).abs() < 1e-15, "depth {i} = {v}");
        }
    }

    #[test]
    fn m2_only_kills_every_m1_facet_at_zero() {
        let e = m2_only(3);
        assert_eq!(e.len(), 1);
        assert_eq!(e[0].trigger, SpallTrigger::Time(0.0));
        assert_eq!(e[0].kill.len(), 12);
        assert!(e[0].kill.iter().all(|f| f.set == FacetSet::M1));
    }
}
