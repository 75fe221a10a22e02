#![doc = include_str!("../README.md")]
#![no_std]
#![deny(unsafe_code)]
#![deny(missing_docs)]

#[cfg(all(target_arch = "arm", target_abi = "eabihf"))]
mod vsqrt;

/// The square root of `x`, correctly rounded (IEEE 754): NaN for negative
/// `x` and NaN, `-0.0` for `-0.0`, infinity for infinity.
#[inline(always)]
pub fn sqrt(x: f32) -> f32 {
    #[cfg(all(target_arch = "arm", target_abi = "eabihf"))]
    {
        vsqrt::sqrt(x)
    }
    #[cfg(not(all(target_arch = "arm", target_abi = "eabihf")))]
    {
        libm::sqrtf(x)
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn special_values_as_ieee_754_says() {
        assert_eq!(super::sqrt(0.0).to_bits(), 0.0_f32.to_bits());
        assert_eq!(super::sqrt(-0.0).to_bits(), (-0.0_f32).to_bits());
        assert_eq!(super::sqrt(f32::INFINITY), f32::INFINITY);
        assert!(super::sqrt(f32::NAN).is_nan());
        assert!(super::sqrt(-f32::MIN_POSITIVE).is_nan());
        assert_eq!(super::sqrt(f32::MAX), 1.844_674_3e19);
    }
}
