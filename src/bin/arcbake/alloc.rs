//! The C allocator's settings for this process, which allocates and frees many buffers of a few
//! hundred kilobytes (the keys, tables and encoded data of every channel, on every thread).
//!
//! By default glibc serves each of them with a fresh `mmap` (or gives the top of its heap back
//! once 128 kB of it is free), so every new buffer faults its pages in and zeroes them again:
//! about a fifth of the processor time of a bake of 500 channels of 2,000 keys
//! (`cargo bench --bench speed`). Buffers under 32 MiB come from the heap instead, which keeps
//! up to 256 MiB free at its top and grows 64 MiB at a time. Peak resident memory is about the
//! same (a page counts once it is touched); memory freed after the peak is kept until the
//! process ends, which for a batch is its largest file's, except what a bake of thousands of
//! channels hands back between its phases (`memory::return_freed` in the library).

/// Applies the settings; nothing where the C library is not glibc. Call before any thread
/// starts.
pub(crate) fn tune() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: `mallopt` only sets allocator parameters; called first thing in `main`, before any
    // other thread allocates. A refused value (returned 0) leaves glibc's default.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 32 << 20);
        libc::mallopt(libc::M_TRIM_THRESHOLD, 256 << 20);
        libc::mallopt(libc::M_TOP_PAD, 64 << 20);
    }
}
