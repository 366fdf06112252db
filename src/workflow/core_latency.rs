//! How long a cache line takes to go from one core to another and back: the figure that
//! tells whether two threads share a cache.
//!
//! On a virtual machine the host may place the two vCPUs on cores that share their L3
//! (an AMD CCX: a round trip of some 50 ns) or on cores that do not (several hundred ns),
//! and may move them while a process runs. Every hand-over between the threads of a step
//! (a join, a stolen task, a node column written by one thread and read by the other)
//! pays that latency, so two-thread timings are only comparable between runs with
//! similar round trips. The benchmark measures it before and after its run.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// The most round trips one measurement makes.
const MAX_ROUND_TRIPS: u64 = 100_000;

/// The mean round trip (ns) of a value passed back and forth between this thread and a
/// second one spinning on the same cache line, over at most 100,000 trips or
/// about `budget` of wall time, whichever ends first (a machine with one core still ends:
/// each trip then waits for the scheduler). `None` if the second thread does not start.
pub fn thread_round_trip_ns(budget: Duration) -> Option<f64> {
    let (ball, stop) = (AtomicU64::new(0), AtomicBool::new(false));
    std::thread::scope(|s| {
        let partner = std::thread::Builder::new()
            .name("round-trip".into())
            .spawn_scoped(s, || {
                // Odd values are served, even ones returned.
                let mut next = 1;
                while !stop.load(Ordering::Relaxed) {
                    if ball.load(Ordering::Acquire) == next {
                        ball.store(next + 1, Ordering::Release);
                        next += 2;
                    }
                    std::hint::spin_loop();
                }
            })
            .ok()?;
        let start = Instant::now();
        let mut trips = 0;
        while trips < MAX_ROUND_TRIPS {
            ball.store(2 * trips + 1, Ordering::Release);
            while ball.load(Ordering::Acquire) != 2 * trips + 2 {
                std::hint::spin_loop();
            }
            trips += 1;
            if trips % 16 == 0 && start.elapsed() > budget {
                break;
            }
        }
        let ns = start.elapsed().as_nanos() as f64 / trips as f64;
        stop.store(true, Ordering::Relaxed);
        partner.join().ok()?;
        Some(ns)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_round_trip_takes_a_positive_finite_time_and_the_measurement_ends() {
        let t0 = Instant::now();
        let ns = thread_round_trip_ns(Duration::from_millis(5)).expect("a second thread");
        assert!(
            ns.is_finite() && ns > 0.0,
            "round trip {ns} ns: expected a finite time > 0"
        );
        // Bounded by the budget plus at most 16 trips (each far below a second).
        assert!(
            t0.elapsed() < Duration::from_secs(5),
            "measurement took {:?} with a budget of 5 ms",
            t0.elapsed()
        );
    }
}
