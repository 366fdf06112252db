/// How a node may move.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Constraint {
    /// All three translations free.
    Free,
    /// Moves along z only (the crushing axis of the process surface): x and y are fixed.
    AlongZ,
    /// Does not move (the rigid base of the process surface).
    Fixed,
    /// Moves with a prescribed velocity (m/s), held in `NodeSet::prescribed_velocity`.
    Prescribed,
}

impl Constraint {
    /// Masks (1 free, 0 constrained) for the x, y and z translations.
    pub fn masks(self) -> [f64; 3] {
        match self {
            Constraint::Free => [1.0, 1.0, 1.0],
            Constraint::AlongZ => [0.0, 0.0, 1.0],
            Constraint::Fixed | Constraint::Prescribed => [0.0, 0.0, 0.0],
        }
    }
}
