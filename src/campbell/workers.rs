//! The Campbell stage's worker threads: a rayon pool of the number of workers asked for,
//! and a worker's panic turned into an error.

use crate::linalg::eigen::ModalError;
use std::any::Any;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// `work()` on a rayon pool of `threads` workers: the current pool when the caller already
/// runs on one of that size (the stages called from [`super::campbell`] share its pool),
/// else a new one. A panic of `work` or of a worker propagates; `Err` only when the pool
/// cannot be started.
pub(super) fn install<R: Send>(
    threads: usize,
    work: impl FnOnce() -> R + Send,
) -> Result<R, ModalError> {
    let threads = threads.max(1);
    if rayon::current_thread_index().is_some() && rayon::current_num_threads() == threads {
        return Ok(work());
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| ModalError::WorkerPool {
            threads,
            message: e.to_string(),
        })?;
    Ok(pool.install(work))
}

/// [`install`], a panic of `work` or of any of its workers becoming
/// [`ModalError::WorkerPanicked`] instead of unwinding further.
pub(super) fn on_workers<R: Send>(
    threads: usize,
    work: impl FnOnce() -> Result<R, ModalError> + Send,
) -> Result<R, ModalError> {
    catch_unwind(AssertUnwindSafe(|| install(threads, work)))
        .unwrap_or_else(|panic| Err(ModalError::WorkerPanicked(panic_message(&*panic))))?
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
    use super::*;
    use rayon::prelude::*;

    #[test]
    fn a_panicking_worker_is_an_error() {
        let items: Vec<usize> = (0..64).collect();
        let result = on_workers(2, || {
            Ok(items
                .par_iter()
                .map(|&i| {
                    if i == 37 {
                        panic!("item {i} failed");
                    }
                    i
                })
                .collect::<Vec<_>>())
        });
        match result {
            Err(e @ ModalError::WorkerPanicked(_)) => assert_eq!(
                e.to_string(),
                "campbell: a worker thread panicked: item 37 failed"
            ),
            other => panic!("expected a worker panic, got {other:?}"),
        }
    }

    #[test]
    fn results_come_in_item_order_on_the_pool_asked_for() {
        let items: Vec<usize> = (0..100).collect();
        let (squares, threads) = on_workers(3, || {
            Ok((
                items.par_iter().map(|&i| i * i).collect::<Vec<_>>(),
                rayon::current_num_threads(),
            ))
        })
        .unwrap();
        assert_eq!(squares, items.iter().map(|&i| i * i).collect::<Vec<_>>());
        assert_eq!(threads, 3);
    }
}
