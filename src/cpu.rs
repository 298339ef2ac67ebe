//! Run-time selection of AVX and AVX2 code on x86-64, without `std`.
//!
//! The default x86-64 target guarantees SSE2 only, so a default `cargo build --release` compiles
//! every loop for 128-bit registers. Two kinds of kernel pay for a wider copy picked at run time:
//!
//! * The kernels whose time is spent in arithmetic across many directions (the batches of
//!   `batch.rs`) take 0.5–0.7× the time when the same source is compiled for AVX (256-bit
//!   registers, three-operand encoding), so they are compiled a second time for AVX and
//!   [`dispatch`] picks one per call.
//! * One direction at `9 ≤ L ≤ 24` in `f32`: the banded recurrence hand-written for AVX2
//!   registers (`recurrence/avx2.rs`, 8 columns a register; AVX2 for its lane permute), about
//!   half the generic code's time; `recurrence.rs` asks [`x86::avx2`] itself, to keep the
//!   direction's components in registers. (One direction at `L ≤ 8` gained nothing, from either:
//!   at `L = 4` an isolated call gains 3–4 % at best (detection out of line, a tail jump to the
//!   copy), while callers that read the basis at once lose more (`Sh::eval` 7–14 %, a
//!   one-channel accumulator 22–26 %), because the copy cannot be inlined into them; at
//!   `L = 5 … 8` the unrolled 4-column code is no slower than the 8-column one.)
//!
//! No copy enables FMA: the compiler never fuses a multiply and an add without being told to,
//! so every copy performs the same IEEE operations in the same order as the SSE2 code, lane by
//! lane, and returns bit-identical results (tested in `batch.rs` and `recurrence/avx2.rs`).
//!
//! Detection reads CPUID leaf 1 (`AVX`, `OSXSAVE`), XCR0 (the OS saves the SSE and AVX register
//! state across context switches, bits 1 and 2) and, for AVX2, leaf 7 — the tests `std`'s
//! `is_x86_feature_detected!` also makes; the result is cached in an atomic. A build for a
//! target that has the feature statically (`-C target-cpu=native` on such a machine, or
//! `-C target-feature=+avx2`) skips the test. Other architectures, and SGX enclaves (where CPUID
//! may not run), always take the plain code.

/// Code that runs unchanged on every target and is compiled a second time with AVX enabled.
///
/// `run` must be `#[inline(always)]`: the AVX copy exists only if its body is inlined into
/// `x86::run_avx`, which carries the `target_feature` attribute.
pub(crate) trait Kernel {
    /// Run the kernel (the same operations whichever copy runs); it writes its results
    /// through the references it holds.
    fn run(self);
}

/// Run `k`, compiled for AVX where this processor and its OS support AVX.
#[inline(always)]
pub(crate) fn dispatch<K: Kernel>(k: K) {
    #[cfg(all(target_arch = "x86_64", not(target_env = "sgx")))]
    if !cfg!(target_feature = "avx") && x86::avx() {
        // SAFETY: `run_avx` needs AVX, and `avx()` has just checked that the processor has it
        // and the operating system saves its registers.
        #[allow(unsafe_code)]
        return unsafe { x86::run_avx(k) };
    }
    k.run()
}

/// CPUID, XCR0 and the AVX copy (x86-64 outside SGX enclaves).
#[cfg(all(target_arch = "x86_64", not(target_env = "sgx")))]
pub(crate) mod x86 {
    use super::Kernel;
    use core::sync::atomic::{AtomicU8, Ordering};

    /// `k.run()` compiled with AVX enabled.
    #[target_feature(enable = "avx")]
    pub(super) fn run_avx<K: Kernel>(k: K) {
        k.run()
    }

    /// The cached answer of [`detect`]: 0 not yet asked, else [`KNOWN`] with the flags below.
    static FEATURES: AtomicU8 = AtomicU8::new(0);
    const KNOWN: u8 = 1;
    const AVX: u8 = 2;
    const AVX2: u8 = 4;

    #[inline]
    fn features() -> u8 {
        match FEATURES.load(Ordering::Relaxed) {
            0 => {
                let f = detect();
                // Threads that race here compute the same answer; relaxed order suffices.
                FEATURES.store(f, Ordering::Relaxed);
                f
            }
            f => f,
        }
    }

    /// Whether this processor has AVX and the operating system has enabled it (cached).
    #[inline]
    pub(crate) fn avx() -> bool {
        features() & AVX != 0
    }

    /// Whether this processor has AVX2 and the operating system has enabled AVX (cached).
    #[inline]
    pub(crate) fn avx2() -> bool {
        features() & AVX2 != 0
    }

    /// CPUID leaf 1 `ECX` bits 27 (`OSXSAVE`) and 28 (`AVX`), then XCR0 bits 1 and 2; for
    /// AVX2, leaf 7 (sub-leaf 0) `EBX` bit 5, where the processor has leaf 7.
    #[cold]
    fn detect() -> u8 {
        use core::arch::x86_64::{__cpuid, __cpuid_count};
        const OSXSAVE: u32 = 1 << 27;
        const AVX_BIT: u32 = 1 << 28;
        const AVX2_BIT: u32 = 1 << 5;
        const SSE_AVX_STATE: u64 = 0b110;
        // SAFETY: every x86-64 processor has CPUID (SGX enclaves, which may not execute it, are
        // excluded by the `cfg`); leaf 7 is asked only where leaf 0 reports it. The intrinsic
        // is safe from Rust 1.94 on; the block is for the declared minimum version.
        #[allow(unsafe_code, unused_unsafe)]
        let (ecx, ebx7) = unsafe {
            let max_leaf = __cpuid(0).eax;
            let ebx7 = if max_leaf >= 7 {
                __cpuid_count(7, 0).ebx
            } else {
                0
            };
            (__cpuid(1).ecx, ebx7)
        };
        if ecx & (OSXSAVE | AVX_BIT) != OSXSAVE | AVX_BIT {
            return KNOWN;
        }
        // SAFETY: XGETBV (read XCR0, which register states the OS saves) exists when the OS has
        // enabled XSAVE, which `OSXSAVE` (just checked) reports.
        #[allow(unsafe_code)]
        let xcr0 = unsafe { core::arch::x86_64::_xgetbv(0) };
        if xcr0 & SSE_AVX_STATE != SSE_AVX_STATE {
            return KNOWN;
        }
        let avx2 = ebx7 & AVX2_BIT != 0;
        KNOWN | AVX | if avx2 { AVX2 } else { 0 }
    }

    #[cfg(test)]
    mod tests {
        extern crate std;

        /// The hand-written test agrees with the standard library's.
        #[test]
        fn detection_agrees_with_std() {
            assert_eq!(super::avx(), std::is_x86_feature_detected!("avx"));
            assert_eq!(super::avx2(), std::is_x86_feature_detected!("avx2"));
            // Second call: the cached answer.
            assert_eq!(super::avx(), std::is_x86_feature_detected!("avx"));
            assert_eq!(super::avx2(), std::is_x86_feature_detected!("avx2"));
        }
    }
}
