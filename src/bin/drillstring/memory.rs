//! The allocator setting of the programs (the CLI and the benchmark).

/// Keeps freed blocks up to 32 MB in the heap for reuse, and up to 64 MB of free memory
/// at its top. glibc's default gives every freed block above 128 KB back to the system,
/// so each Newton iteration, Krylov block and band assembly would pay page faults on
/// fresh memory (the page faults and their cost: docs/performance.md). Called once, at
/// the start.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
pub fn keep_freed_memory() {
    // SAFETY: mallopt only sets two of the allocator's parameters, under the allocator's
    // own lock; a rejected value leaves the default.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 32 << 20);
        libc::mallopt(libc::M_TRIM_THRESHOLD, 64 << 20);
    }
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
pub fn keep_freed_memory() {}
