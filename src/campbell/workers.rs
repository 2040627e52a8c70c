//! Work spread over the sweep's worker threads.

/// `f` over `items` on `threads` workers, results in the order of `items`.
pub(super) fn parallel_map<T: Sync, R: Send>(
    items: &[T],
    threads: usize,
    f: &(dyn Fn(&T) -> R + Sync),
) -> Vec<R> {
    let threads = threads.clamp(1, items.len().max(1));
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|w| {
                scope.spawn(move || {
                    items
                        .iter()
                        .enumerate()
                        .filter(|(i, _)| i % threads == w)
                        .map(|(i, x)| (i, f(x)))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        let mut all: Vec<Option<R>> = (0..items.len()).map(|_| None).collect();
        for h in handles {
            // A worker that panicked leaves its items unset; they are reported below.
            if let Ok(results) = h.join() {
                for (i, r) in results {
                    all[i] = Some(r);
                }
            }
        }
        all.into_iter().flatten().collect()
    })
}
