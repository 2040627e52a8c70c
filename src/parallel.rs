//! Two-way parallelism for the stages that run once per case (basis, energy split,
//! reduction). Work is always split in the same two fixed halves, whatever the number of
//! cores, so that sums of partial results, and every output, are the same on any machine.

/// `(f(), g())`, on two threads when the machine has two cores or more.
pub fn pair<A: Send, B: Send>(
    f: impl FnOnce() -> A + Send,
    g: impl FnOnce() -> B + Send,
) -> (A, B) {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    if cores < 2 {
        return (f(), g());
    }
    std::thread::scope(|scope| {
        let other = scope.spawn(g);
        let a = f();
        match other.join() {
            Ok(b) => (a, b),
            Err(panic) => std::panic::resume_unwind(panic),
        }
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn pair_returns_both_results_in_order() {
        let data: Vec<u64> = (1..=1000).collect();
        let (a, b) = super::pair(
            || data[..500].iter().sum::<u64>(),
            || data[500..].iter().sum::<u64>(),
        );
        assert_eq!((a, b), (125_250, 375_250));
    }
}
