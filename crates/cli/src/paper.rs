//! The paper's published measurements (Jones, Perry, Callahan 2001, §4.1), as data, so every
//! report sets ours beside them: Table 1 (shader and static-phase evaluations, ratio U, per
//! object of the three animations) and the mean anisotropy A of Bowling (Table 3's text).

/// One row of the paper's Table 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperRow {
    /// Our built-in scene of the animation.
    pub scene: &'static str,
    /// The paper's object name.
    pub object: &'static str,
    /// Our report groups that make up the object.
    pub groups: &'static [&'static str],
    /// Shader (dynamic-phase) evaluations.
    pub shader_evals: f64,
    /// Static-phase evaluations.
    pub static_evals: f64,
    /// Reuse ratio U.
    pub ratio: f64,
}

/// The paper's Table 1. Walking lists only the walls; ours are walls and wainscot.
pub const TABLE1: &[PaperRow] = &[
    PaperRow {
        scene: "bowling",
        object: "Floor",
        groups: &["lane"],
        shader_evals: 3.2e7,
        static_evals: 1.7e6,
        ratio: 19.0,
    },
    PaperRow {
        scene: "bowling",
        object: "Pins",
        groups: &["pins"],
        shader_evals: 6.8e7,
        static_evals: 5.4e6,
        ratio: 13.0,
    },
    PaperRow {
        scene: "bowling",
        object: "Ball",
        groups: &["ball"],
        shader_evals: 1.2e7,
        static_evals: 5.0e5,
        ratio: 24.0,
    },
    PaperRow {
        scene: "spinning",
        object: "Teapot",
        groups: &["teapot"],
        shader_evals: 2.1e7,
        static_evals: 2.6e6,
        ratio: 8.0,
    },
    PaperRow {
        scene: "spinning",
        object: "Floor",
        groups: &["floor"],
        shader_evals: 9.7e6,
        static_evals: 2.7e5,
        ratio: 36.0,
    },
    PaperRow {
        scene: "walking",
        object: "Walls",
        groups: &["walls", "wainscot"],
        shader_evals: 1.0e8,
        static_evals: 1.2e7,
        ratio: 8.0,
    },
];

/// The paper's mean anisotropy A (probes per lookup) of Bowling.
pub const BOWLING_MEAN_PROBES: f64 = 2.5;

/// The paper's rows of `scene`, in table order.
pub fn rows(scene: &str) -> impl Iterator<Item = &'static PaperRow> + '_ {
    TABLE1.iter().filter(move |r| r.scene == scene)
}

/// The row of `scene` that our group `group` belongs to.
pub fn row_of(scene: &str, group: &str) -> Option<&'static PaperRow> {
    rows(scene).find(|r| r.groups.contains(&group))
}

/// The paper's share of `row` in its animation's shader evaluations (the rows it lists), where
/// it lists more than one object (Walking lists only the walls: no share to compare).
pub fn share(row: &PaperRow) -> Option<f64> {
    let listed: Vec<f64> = rows(row.scene).map(|r| r.shader_evals).collect();
    (listed.len() > 1).then(|| row.shader_evals / listed.iter().sum::<f64>())
}

/// The paper's mean anisotropy of `scene`, where it gives one.
pub fn mean_probes(scene: &str) -> Option<f64> {
    (scene == "bowling").then_some(BOWLING_MEAN_PROBES)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shares_are_the_issues_and_ratios_are_the_tables_quotients() {
        let pins = row_of("bowling", "pins").unwrap();
        assert!((share(pins).unwrap() - 0.607).abs() < 0.005);
        assert!((share(row_of("spinning", "teapot").unwrap()).unwrap() - 0.684).abs() < 0.005);
        assert_eq!(share(row_of("walking", "walls").unwrap()), None);
        for r in TABLE1 {
            // The published ratio is the quotient of the published counts, rounded.
            let q = r.shader_evals / r.static_evals;
            assert!(
                (q - r.ratio).abs() / r.ratio < 0.12,
                "{}: {q} vs {}",
                r.object,
                r.ratio
            );
        }
        assert_eq!(row_of("walking", "wainscot").unwrap().object, "Walls");
        assert!(row_of("bowling-approach", "lane").is_none());
    }
}
