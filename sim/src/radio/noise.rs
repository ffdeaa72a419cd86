//! Counter-based random numbers: stable 64-bit keys for named things, and uniform and
//! Gaussian draws that are pure functions of (key, counter).
//!
//! The radio's fading and missed scans are drawn this way rather than from a running
//! generator, so a reading depends only on the seed, the link and the time: a survey resumed
//! half-way, or split over threads, gives the same bytes.

/// A stable key from a string (FNV-1a, 64 bit), mixed.
pub fn key_of(text: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.as_bytes() {
        h ^= *b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    mix(h)
}

/// Combines two keys (order matters).
#[inline(always)]
pub fn combine(a: u64, b: u64) -> u64 {
    mix(a ^ b.wrapping_add(0x9e37_79b9_7f4a_7c15).wrapping_add(a << 6))
}

/// SplitMix64's finalizer: a bijective mix of 64 bits (Steele, Lea & Flood, OOPSLA 2014).
#[inline(always)]
pub fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A uniform number in [0, 1) from 64 random bits (the top 53).
#[inline(always)]
pub fn unit(bits: u64) -> f64 {
    (bits >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Number of entries of [`GaussTable`]; an index takes this many bits.
pub const GAUSS_BITS: u32 = 10;

/// Quantiles of a real Gaussian of variance 1/2 (one quadrature of a unit-power complex
/// Gaussian), at the centres of 2^GAUSS_BITS equal-probability bins, rescaled to the exact
/// variance: a 10-bit index drawn uniformly gives a Gaussian draw.
pub struct GaussTable {
    values: [f32; 1 << GAUSS_BITS],
}

impl GaussTable {
    /// Builds the table (Acklam's inverse normal CDF).
    pub fn new() -> Self {
        let n = 1usize << GAUSS_BITS;
        let mut q = vec![0.0f64; n];
        for (i, v) in q.iter_mut().enumerate() {
            *v = inverse_normal_cdf((i as f64 + 0.5) / n as f64);
        }
        let var = q.iter().map(|x| x * x).sum::<f64>() / n as f64;
        let scale = (0.5 / var).sqrt();
        let mut values = [0.0f32; 1 << GAUSS_BITS];
        for (v, x) in values.iter_mut().zip(&q) {
            *v = (x * scale) as f32;
        }
        GaussTable { values }
    }

    /// The largest magnitude in the table.
    pub fn max_abs(&self) -> f32 {
        self.values.iter().fold(0.0f32, |m, v| m.max(v.abs()))
    }

    /// The draw for index `i` (only its low GAUSS_BITS bits count).
    #[inline(always)]
    pub fn get(&self, i: u64) -> f32 {
        self.values[(i & ((1 << GAUSS_BITS) - 1)) as usize]
    }
}

impl Default for GaussTable {
    fn default() -> Self {
        GaussTable::new()
    }
}

/// The standard normal quantile of `p` in (0, 1) (P. J. Acklam's rational approximation,
/// relative error below 1.15e-9). The coefficients are quoted as published.
#[allow(clippy::excessive_precision)]
pub fn inverse_normal_cdf(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969683028665376e1,
        2.209460984245205e2,
        -2.759285104469687e2,
        1.383577518672690e2,
        -3.066479806614716e1,
        2.506628277459239,
    ];
    const B: [f64; 5] = [
        -5.447609879822406e1,
        1.615858368580409e2,
        -1.556989798598866e2,
        6.680131188771972e1,
        -1.328068155288572e1,
    ];
    const C: [f64; 6] = [
        -7.784894002430293e-3,
        -3.223964580411365e-1,
        -2.400758277161838,
        -2.549732539343734,
        4.374664141464968,
        2.938163982698783,
    ];
    const D: [f64; 4] = [
        7.784695709041462e-3,
        3.224671290700398e-1,
        2.445134137142996,
        3.754408661907416,
    ];
    let p_low = 0.02425;
    if p < p_low {
        let q = (-2.0 * p.ln()).sqrt();
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    } else if p <= 1.0 - p_low {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        -inverse_normal_cdf(1.0 - p)
    }
}

/// 10·log10(x) for a positive finite `x`, to about 1e-5 dB, from the float's exponent and a
/// polynomial in its mantissa: plain multiplies and adds, so every machine gives the same bits.
#[inline(always)]
pub fn fast_db(x: f32) -> f32 {
    let bits = x.to_bits();
    let exponent = ((bits >> 23) & 0xff) as i32 - 127;
    // Mantissa m in [1, 2); use m/√2 in [0.707, 1.414) so the polynomial's variable is small.
    let m = f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000);
    let (m, exponent) = if m > std::f32::consts::SQRT_2 {
        (m * 0.5, exponent + 1)
    } else {
        (m, exponent)
    };
    // ln(m) as a degree-6 polynomial in t = m − 1, interpolated at the Chebyshev nodes of
    // [√½, √2]: error below 2e-6 (1e-5 dB), and no division.
    let t = m - 1.0;
    let ln_m = -1.175_500_3e-6
        + t * (1.000_01
            + t * (-0.499_773_64
                + t * (0.332_424_9
                    + t * (-0.256_027_23 + t * (0.221_747_58 + t * -0.136_236_88)))));
    // 10/ln 10 and 10·log10(2).
    4.342_944_8 * ln_m + 3.010_3 * exponent as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_db_matches_log10() {
        for &x in &[1e-12f32, 3.7e-7, 0.01, 0.5, 0.9999, 1.0, 1.5, 2.0, 7.3, 1e6] {
            let exact = 10.0 * (x as f64).log10();
            assert!(
                (fast_db(x) as f64 - exact).abs() < 2e-4,
                "{x}: {} vs {exact}",
                fast_db(x)
            );
        }
    }

    #[test]
    fn gauss_table_has_the_variance_of_one_quadrature_and_gaussian_tails() {
        let t = GaussTable::new();
        let n = 1u64 << GAUSS_BITS;
        let var: f64 = (0..n).map(|i| (t.get(i) as f64).powi(2)).sum::<f64>() / n as f64;
        assert!((var - 0.5).abs() < 1e-6, "{var}");
        let mean: f64 = (0..n).map(|i| t.get(i) as f64).sum::<f64>() / n as f64;
        assert!(mean.abs() < 1e-6);
        // Share beyond 2σ (σ = 1/√2): 4.55 % for a Gaussian.
        let beyond = (0..n)
            .filter(|&i| t.get(i).abs() > 2.0 / 2f32.sqrt())
            .count();
        assert!((beyond as f64 / n as f64 - 0.0455).abs() < 0.003);
    }

    #[test]
    fn keys_are_stable_and_distinct() {
        assert_eq!(key_of("AP-01"), key_of("AP-01"));
        assert_ne!(key_of("AP-01"), key_of("AP-02"));
        assert_ne!(combine(1, 2), combine(2, 1));
        let u = unit(u64::MAX);
        assert!(u < 1.0 && u > 0.999_999);
    }
}
