//! Spalls: scheduled events that kill facets (their contacts and ties die within one step).

mod schedule;

pub use schedule::{SpallEvent, SpallRecord, SpallSchedule, SpallTrigger};
