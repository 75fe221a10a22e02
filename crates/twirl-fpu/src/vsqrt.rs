//! `vsqrt.f32`, the hard-float ARM FPU's square root (Cortex-M4F: one
//! instruction, 14 cycles), which stable Rust reaches only by inline
//! assembly on `no_std` targets.
//!
//! The operand goes through s15 by `vmov` from and to a core register:
//! rustc refuses `sreg` operands on thumbv7em-none-eabihf (the class asks
//! for the `vfp2` feature, which would also allow double-precision code the
//! M4F's single-precision FPU cannot run), but it accepts s15 as a named
//! clobber.
#![allow(unsafe_code)]

/// `vsqrt.f32` of `x`.
#[inline(always)]
pub(crate) fn sqrt(x: f32) -> f32 {
    let bits: u32;
    // SAFETY: register-only arithmetic on s15, declared clobbered; no
    // memory, no stack, no flags. vsqrt.f32 is in every VFP of a hard-float
    // ARM target (the cfg that selects this module).
    unsafe {
        core::arch::asm!(
            "vmov s15, {x}",
            "vsqrt.f32 s15, s15",
            "vmov {y}, s15",
            x = in(reg) x.to_bits(),
            y = lateout(reg) bits,
            out("s15") _,
            options(pure, nomem, nostack, preserves_flags),
        );
    }
    f32::from_bits(bits)
}
