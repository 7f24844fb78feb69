//! The buffer the motion values land in, asked to sit on huge pages when it is large.
//!
//! Why: a 100 MB file's 54 MB of f32s are written once, front to back, into memory the
//! process has never touched, and with 4 KiB pages the kernel's 13,000 page faults took a
//! fifth of the parse. On Linux, where transparent huge pages are commonly lent only to
//! memory that asks (`madvise`), a large buffer asks; elsewhere, or where the kernel
//! declines, nothing changes but the fault count.

/// Below this many bytes a buffer cannot span a whole 2 MiB huge page worth asking for.
#[cfg(target_os = "linux")]
const HUGE_PAGE: usize = 2 << 20;

/// An empty vector with room for `capacity` values.
pub(crate) fn with_capacity(capacity: usize) -> Vec<f32> {
    let values = Vec::with_capacity(capacity);
    #[cfg(target_os = "linux")]
    advise_huge_pages(&values);
    values
}

/// Asks for huge pages over the whole 2 MiB pages inside `values`' allocation.
#[cfg(target_os = "linux")]
fn advise_huge_pages(values: &Vec<f32>) {
    let start = values.as_ptr() as usize;
    let end = start + values.capacity() * size_of::<f32>();
    let first = start.next_multiple_of(HUGE_PAGE);
    let last = end / HUGE_PAGE * HUGE_PAGE;
    if last > first {
        // SAFETY: the range lies inside the vector's own allocation, and MADV_HUGEPAGE
        // changes only how the kernel backs it, never its contents. A refusal (an old kernel,
        // huge pages switched off) leaves the memory as it was, so its result is not needed.
        unsafe {
            libc::madvise(
                first as *mut libc::c_void,
                last - first,
                libc::MADV_HUGEPAGE,
            );
        }
    }
}
