//! A hint to the processor that memory will be read soon.

/// Asks the processor to bring the cache line holding `value` closer, without waiting for
/// it: for a walk that knows which node it will read next before it reads it. Nothing is
/// read, so the hint cannot change a result; on other processors it does nothing.
#[inline(always)]
pub(crate) fn prefetch<T>(value: &T) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        // SAFETY: SSE, which the instruction needs, is part of every x86-64 processor,
        // and a prefetch reads nothing: any address is allowed, and this one is valid.
        unsafe { _mm_prefetch::<_MM_HINT_T0>(std::ptr::from_ref(value).cast::<i8>()) };
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = value;
}
