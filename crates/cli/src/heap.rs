//! The process's heap policy: memory a frame frees stays in the process for the next frame.
//!
//! glibc's allocator hands the free top of its heap back to the kernel once it exceeds 128 KiB
//! and serves blocks from 128 KiB up with their own `mmap`, so the buffers a frame frees at its
//! end were faulted in again, page by page, by the next frame: 66 000–190 000 page faults and
//! up to 0.8 s of kernel time in one 96-frame render of bowling-approach at 320×180
//! (MEASUREMENTS.md, fourteenth round). The command raises both thresholds once at start-up; a
//! library leaves its host's allocator alone.

/// Raise glibc's trim and `mmap` thresholds (no-op where the C library is not glibc).
pub fn keep_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    #[allow(unsafe_code)]
    // SAFETY: `mallopt` only sets parameters of the allocator, under the allocator's own lock,
    // and takes no pointers.
    unsafe {
        // The largest mmap threshold glibc accepts on 64-bit (DEFAULT_MMAP_THRESHOLD_MAX); a
        // refused setting keeps the default, which costs time, never correctness.
        libc::mallopt(libc::M_MMAP_THRESHOLD, 32 << 20);
        libc::mallopt(libc::M_TRIM_THRESHOLD, 256 << 20);
    }
}
