//! Run-time selection of AVX code on x86-64, without `std`.
//!
//! The default x86-64 target guarantees SSE2 only, so a default `cargo build --release` compiles
//! every loop for 128-bit registers. The kernels whose time is spent in arithmetic across many
//! directions (the batches of `batch.rs`) take 0.5–0.7× the time when the same source is
//! compiled for AVX (256-bit registers, three-operand encoding), so they are compiled a second
//! time for AVX and picked here, once per call, from what the processor and the operating system
//! support. (One direction at `L = 4` gained nothing: the check and the extra call cost about what
//! the encoding saves.)
//!
//! Only AVX (not FMA or AVX2) is enabled: the compiler never fuses a multiply and an add
//! without being told to, so the AVX copy performs the same IEEE operations in the same order
//! as the SSE2 copy, lane by lane, and returns bit-identical results (tested in `batch.rs`).
//!
//! Detection reads CPUID leaf 1 (`AVX`, `OSXSAVE`) and XCR0 (the OS saves the SSE and AVX
//! register state across context switches, bits 1 and 2), the test `std`'s
//! `is_x86_feature_detected!("avx")` also makes; the result is cached in an atomic. A build for a
//! target that has AVX statically (`-C target-cpu=native` on such a machine, or
//! `-C target-feature=+avx`) skips the test. Other architectures, and SGX enclaves (where CPUID
//! may not run), always take the plain copy.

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

    /// The cached answer of [`detect`]: 0 not yet asked, 1 no, 2 yes.
    static AVX: AtomicU8 = AtomicU8::new(0);

    /// Whether this processor has AVX and the operating system has enabled it (cached).
    #[inline]
    pub(crate) fn avx() -> bool {
        match AVX.load(Ordering::Relaxed) {
            0 => {
                let yes = detect();
                // Threads that race here compute the same answer; relaxed order suffices.
                AVX.store(if yes { 2 } else { 1 }, Ordering::Relaxed);
                yes
            }
            s => s == 2,
        }
    }

    /// CPUID leaf 1 `ECX` bits 27 (`OSXSAVE`) and 28 (`AVX`), then XCR0 bits 1 and 2.
    #[cold]
    fn detect() -> bool {
        use core::arch::x86_64::__cpuid;
        const OSXSAVE: u32 = 1 << 27;
        const AVX: u32 = 1 << 28;
        const SSE_AVX_STATE: u64 = 0b110;
        // SAFETY: every x86-64 processor has CPUID (SGX enclaves, which may not execute it, are
        // excluded by the `cfg`). The intrinsic is safe from Rust 1.94 on; the block is for the
        // declared minimum version.
        #[allow(unsafe_code, unused_unsafe)]
        let ecx = unsafe { __cpuid(1) }.ecx;
        if ecx & (OSXSAVE | AVX) != OSXSAVE | AVX {
            return false;
        }
        // SAFETY: XGETBV (read XCR0, which register states the OS saves) exists when the OS has
        // enabled XSAVE, which `OSXSAVE` (just checked) reports.
        #[allow(unsafe_code)]
        let xcr0 = unsafe { core::arch::x86_64::_xgetbv(0) };
        xcr0 & SSE_AVX_STATE == SSE_AVX_STATE
    }

    #[cfg(test)]
    mod tests {
        extern crate std;

        /// The hand-written test agrees with the standard library's.
        #[test]
        fn detection_agrees_with_std() {
            assert_eq!(super::avx(), std::is_x86_feature_detected!("avx"));
            // Second call: the cached answer.
            assert_eq!(super::avx(), std::is_x86_feature_detected!("avx"));
        }
    }
}
