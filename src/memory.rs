//! Handing freed memory back to the system between the phases of a bake.

/// Freed bytes from which [`return_freed`] is worth its walk over the allocator's heaps.
pub(crate) const WORTH_RETURNING: usize = 8 << 20;

/// Asks the allocator to give its free memory back to the system.
///
/// glibc keeps a freed block that lies inside one of its heaps mapped until something else
/// reuses it (the binary's settings, `src/bin/arcbake/alloc.rs`, keep up to 256 MiB so): a file
/// read by a worker thread sits in that thread's heap, and so do the scratch lists of re-timing
/// tens of thousands of channels. Without this, what a phase lets go of stays in the process's
/// resident memory for the rest of the bake, and the next phase's peak adds to it. What is
/// handed back is faulted in again when reused, so this is for the large steps only. Elsewhere
/// (other allocators, other systems) this does nothing.
pub(crate) fn return_freed() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: `malloc_trim` only returns free pages of the allocator's own heaps to the
    // system; it changes no allocation in use.
    unsafe {
        libc::malloc_trim(0);
    }
}
