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

/// Where a scan puts its values, in file order: a vector that grows as needed, or `Slots`,
/// a fixed run of a vector's spare room that two threads fill side by side.
// Only the eight-at-a-time reader (x86_64) appends eight at once or patches a value.
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
pub(crate) trait ValueSink {
    fn push(&mut self, value: f32);

    /// Appends the first `take` (at most eight) of `values`.
    fn push_first(&mut self, values: &[f32; 8], take: usize);

    /// How many values it holds.
    fn len(&self) -> usize;

    /// Replaces value `index`, one already appended (others are left alone).
    fn set(&mut self, index: usize, value: f32);
}

impl ValueSink for Vec<f32> {
    #[inline(always)]
    fn push(&mut self, value: f32) {
        Vec::push(self, value);
    }

    #[inline(always)]
    fn push_first(&mut self, values: &[f32; 8], take: usize) {
        let take = take.min(8);
        self.reserve(8);
        let len = self.len();
        // SAFETY: `reserve` made room for eight values past `len`; all eight are written
        // (one store, where a copy of `take` would be a loop) and the first `take` kept.
        unsafe {
            self.as_mut_ptr()
                .add(len)
                .cast::<[f32; 8]>()
                .write_unaligned(*values);
            self.set_len(len + take);
        }
    }

    #[inline(always)]
    fn len(&self) -> usize {
        Vec::len(self)
    }

    #[inline(always)]
    fn set(&mut self, index: usize, value: f32) {
        if let Some(slot) = self.get_mut(index) {
            *slot = value;
        }
    }
}

/// A run of slots filled front to back. A value past the last slot is dropped and marks the
/// run as overflowed: the caller sized it from a count of the tokens, so that is a bug the
/// caller answers by scanning again into a vector, never memory written out of bounds.
pub(crate) struct Slots<'a> {
    slots: &'a mut [std::mem::MaybeUninit<f32>],
    filled: usize,
    overflowed: bool,
}

impl<'a> Slots<'a> {
    pub fn new(slots: &'a mut [std::mem::MaybeUninit<f32>]) -> Slots<'a> {
        Slots {
            slots,
            filled: 0,
            overflowed: false,
        }
    }

    /// Whether every slot holds a value and none was dropped.
    pub fn exactly_full(&self) -> bool {
        self.filled == self.slots.len() && !self.overflowed
    }
}

impl ValueSink for Slots<'_> {
    #[inline(always)]
    fn push(&mut self, value: f32) {
        match self.slots.get_mut(self.filled) {
            Some(slot) => {
                slot.write(value);
                self.filled += 1;
            }
            None => self.overflowed = true,
        }
    }

    #[inline(always)]
    fn push_first(&mut self, values: &[f32; 8], take: usize) {
        let take = take.min(8);
        match self.slots.get_mut(self.filled..self.filled + 8) {
            Some(eight) => {
                for (slot, &value) in eight.iter_mut().zip(values) {
                    slot.write(value);
                }
                self.filled += take;
            }
            None => values[..take].iter().for_each(|&value| self.push(value)),
        }
    }

    #[inline(always)]
    fn len(&self) -> usize {
        self.filled
    }

    #[inline(always)]
    fn set(&mut self, index: usize, value: f32) {
        if let Some(slot) = self.slots[..self.filled].get_mut(index) {
            slot.write(value);
        }
    }
}
