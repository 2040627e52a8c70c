//! Two-way parallelism for the stages that run once per case (statics, basis, energy
//! split, reduction). Work is always split in the same two fixed halves, whatever the
//! number of cores, so that sums of partial results, and every output, are the same on
//! any machine. And the rayon pool of a stage that works over many items (the Campbell
//! sweep, the forced response's speeds, the operating map's WOB values): [`on_pool`].

use std::any::Any;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Work on fewer dofs than this runs both halves on the calling thread: handing a half to
/// another thread, and its first touches of memory there, cost more than half the work
/// saves (see docs/performance.md).
pub const PARALLEL_DOFS: usize = 16384;

/// The machine's cores, asked once: `available_parallelism` reads the cgroup files on
/// Linux at every call, which costs more than a band product of a small model (the time
/// domain calls `pair` a few times a step).
fn cores() -> usize {
    static CORES: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
    *CORES.get_or_init(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

/// `(f(), g())` for the two halves of a work on `dofs` degrees of freedom: in parallel
/// (`rayon::join`, on the current rayon pool or the global one) when the machine has two
/// cores or more and the work is large enough ([`PARALLEL_DOFS`]), else one after the
/// other on the calling thread (the same arithmetic either way). A panic of either half
/// propagates to the caller.
pub fn pair<A: Send, B: Send>(
    dofs: usize,
    f: impl FnOnce() -> A + Send,
    g: impl FnOnce() -> B + Send,
) -> (A, B) {
    if cores() < 2 || dofs < PARALLEL_DOFS {
        return (f(), g());
    }
    rayon::join(f, g)
}

/// `(f(), g())` for two independent stages (the buckling stage beside the basis): at the
/// same time (`rayon::join`) when the machine has two cores or more, else one after the
/// other. Their results do not depend on it.
pub fn beside<A: Send, B: Send>(
    f: impl FnOnce() -> A + Send,
    g: impl FnOnce() -> B + Send,
) -> (A, B) {
    if cores() < 2 {
        return (f(), g());
    }
    rayon::join(f, g)
}

/// A pool of workers that failed: its owner (a stage) names itself in its own error.
#[derive(Debug, thiserror::Error)]
pub enum PoolError {
    /// The work or one of its workers panicked (the panic's message).
    #[error("a worker thread panicked: {0}")]
    Panicked(String),
    #[error("could not start a pool of {threads} worker threads: {message}")]
    Start { threads: usize, message: String },
}

/// `work()` on a rayon pool of `threads` workers (at least one): the current pool when
/// the caller already runs on one of that size (a stage's parts share its pool), else a
/// new one. A panic of `work` or of any of its workers is [`PoolError::Panicked`] instead
/// of unwinding further.
pub fn on_pool<R: Send>(threads: usize, work: impl FnOnce() -> R + Send) -> Result<R, PoolError> {
    let threads = threads.max(1);
    let run = || -> Result<R, PoolError> {
        if rayon::current_thread_index().is_some() && rayon::current_num_threads() == threads {
            return Ok(work());
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| PoolError::Start {
                threads,
                message: e.to_string(),
            })?;
        Ok(pool.install(work))
    };
    catch_unwind(AssertUnwindSafe(run))
        .unwrap_or_else(|panic| Err(PoolError::Panicked(panic_message(&*panic))))
}

/// The message of a panic (`panic!` with a literal or a formatted message).
fn panic_message(panic: &(dyn Any + Send)) -> String {
    if let Some(s) = panic.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = panic.downcast_ref::<String>() {
        s.clone()
    } else {
        "(no message)".to_string()
    }
}

#[cfg(test)]
mod tests {
    use rayon::prelude::*;

    #[test]
    fn a_panicking_worker_is_an_error() {
        let items: Vec<usize> = (0..64).collect();
        let result = super::on_pool(2, || {
            items
                .par_iter()
                .map(|&i| {
                    if i == 37 {
                        panic!("item {i} failed");
                    }
                    i
                })
                .collect::<Vec<_>>()
        });
        match result {
            Err(e @ super::PoolError::Panicked(_)) => {
                assert_eq!(e.to_string(), "a worker thread panicked: item 37 failed")
            }
            other => panic!("expected a worker panic, got {other:?}"),
        }
    }

    #[test]
    fn results_come_in_item_order_on_the_pool_asked_for() {
        let items: Vec<usize> = (0..100).collect();
        let (squares, threads) = super::on_pool(3, || {
            (
                items.par_iter().map(|&i| i * i).collect::<Vec<_>>(),
                rayon::current_num_threads(),
            )
        })
        .unwrap();
        assert_eq!(squares, items.iter().map(|&i| i * i).collect::<Vec<_>>());
        assert_eq!(threads, 3);
    }

    #[test]
    fn pair_returns_both_results_in_order() {
        let data: Vec<u64> = (1..=1000).collect();
        for dofs in [10, super::PARALLEL_DOFS] {
            let (a, b) = super::pair(
                dofs,
                || data[..500].iter().sum::<u64>(),
                || data[500..].iter().sum::<u64>(),
            );
            assert_eq!((a, b), (125_250, 375_250));
        }
    }
}
