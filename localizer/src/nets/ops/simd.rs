//! A 16-lane f32 vector that means the same on every instruction set: AVX-512 holds it in one
//! register, AVX2 in two, the portable fallback in an array. Kernels written against [`V16`]
//! with fused multiply-adds therefore give the same bits on any of them, so results do not
//! depend on the machine's vector width.

use std::sync::OnceLock;

/// Lanes of the logical vector.
pub const LANES: usize = 16;

/// The instruction set a kernel runs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Isa {
    /// Plain Rust, one lane at a time (fused multiply-add through `f32::mul_add`).
    Portable,
    /// x86-64 AVX2 with FMA: two 8-lane registers per vector.
    Avx2,
    /// x86-64 AVX-512F: one 16-lane register per vector.
    Avx512,
}

impl Isa {
    /// The fastest instruction set this CPU has, detected once.
    pub fn best() -> Isa {
        static BEST: OnceLock<Isa> = OnceLock::new();
        *BEST.get_or_init(|| {
            Isa::all()
                .into_iter()
                .rev()
                .find(|i| i.available())
                .unwrap_or(Isa::Portable)
        })
    }

    /// Every instruction set, slowest first.
    pub fn all() -> [Isa; 3] {
        [Isa::Portable, Isa::Avx2, Isa::Avx512]
    }

    /// Whether this CPU can run it.
    pub fn available(self) -> bool {
        match self {
            Isa::Portable => true,
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma"),
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => is_x86_feature_detected!("avx512f"),
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }
}

/// A vector of [`LANES`] f32. All methods are `unsafe`: pointers must be valid for the lanes
/// they touch, and the type's instruction set must be available.
pub trait V16: Copy {
    /// All lanes zero.
    unsafe fn zero() -> Self;
    /// All lanes `x`.
    unsafe fn splat(x: f32) -> Self;
    /// Lanes from `p[0..16]`.
    unsafe fn load(p: *const f32) -> Self;
    /// Lanes from `p[0..n]`, the others zero; reads nothing past `p[n - 1]`.
    unsafe fn load_first(p: *const f32, n: usize) -> Self;
    /// Writes the lanes to `p[0..16]`.
    unsafe fn store(self, p: *mut f32);
    /// `self · a + acc`, rounded once.
    unsafe fn mul_add(self, a: Self, acc: Self) -> Self;
    /// The lanes as an array.
    unsafe fn to_array(self) -> [f32; LANES];
}

/// Sum of the lanes, in lane order (the same on every instruction set).
#[inline(always)]
pub fn lane_sum(lanes: [f32; LANES]) -> f32 {
    lanes.iter().fold(0.0, |s, &v| s + v)
}

/// The portable vector.
#[derive(Clone, Copy)]
pub struct Portable([f32; LANES]);

impl V16 for Portable {
    #[inline(always)]
    unsafe fn zero() -> Self {
        Portable([0.0; LANES])
    }
    #[inline(always)]
    unsafe fn splat(x: f32) -> Self {
        Portable([x; LANES])
    }
    #[inline(always)]
    unsafe fn load(p: *const f32) -> Self {
        unsafe { Portable(std::ptr::read_unaligned(p as *const [f32; LANES])) }
    }
    #[inline(always)]
    unsafe fn load_first(p: *const f32, n: usize) -> Self {
        unsafe {
            let mut v = [0.0; LANES];
            std::ptr::copy_nonoverlapping(p, v.as_mut_ptr(), n.min(LANES));
            Portable(v)
        }
    }
    #[inline(always)]
    unsafe fn store(self, p: *mut f32) {
        unsafe { std::ptr::write_unaligned(p as *mut [f32; LANES], self.0) }
    }
    #[inline(always)]
    unsafe fn mul_add(self, a: Self, acc: Self) -> Self {
        let mut r = acc.0;
        for ((r, s), a) in r.iter_mut().zip(self.0).zip(a.0) {
            *r = s.mul_add(a, *r);
        }
        Portable(r)
    }
    #[inline(always)]
    unsafe fn to_array(self) -> [f32; LANES] {
        self.0
    }
}

#[cfg(target_arch = "x86_64")]
pub use x86::{Avx2, Avx512};

#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::{LANES, V16};
    use std::arch::x86_64::*;

    /// Two AVX2 registers.
    #[derive(Clone, Copy)]
    pub struct Avx2(__m256, __m256);

    /// Lane mask for `_mm256_maskload_ps`: lanes below `n` set.
    #[inline(always)]
    unsafe fn mask8(n: usize) -> __m256i {
        unsafe {
            let idx = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
            _mm256_cmpgt_epi32(_mm256_set1_epi32(n.min(8) as i32), idx)
        }
    }

    impl V16 for Avx2 {
        #[inline(always)]
        unsafe fn zero() -> Self {
            unsafe { Avx2(_mm256_setzero_ps(), _mm256_setzero_ps()) }
        }
        #[inline(always)]
        unsafe fn splat(x: f32) -> Self {
            unsafe {
                let v = _mm256_set1_ps(x);
                Avx2(v, v)
            }
        }
        #[inline(always)]
        unsafe fn load(p: *const f32) -> Self {
            unsafe { Avx2(_mm256_loadu_ps(p), _mm256_loadu_ps(p.add(8))) }
        }
        #[inline(always)]
        unsafe fn load_first(p: *const f32, n: usize) -> Self {
            unsafe {
                let lo = _mm256_maskload_ps(p, mask8(n));
                let hi = if n > 8 {
                    _mm256_maskload_ps(p.add(8), mask8(n - 8))
                } else {
                    _mm256_setzero_ps()
                };
                Avx2(lo, hi)
            }
        }
        #[inline(always)]
        unsafe fn store(self, p: *mut f32) {
            unsafe {
                _mm256_storeu_ps(p, self.0);
                _mm256_storeu_ps(p.add(8), self.1);
            }
        }
        #[inline(always)]
        unsafe fn mul_add(self, a: Self, acc: Self) -> Self {
            unsafe {
                Avx2(
                    _mm256_fmadd_ps(self.0, a.0, acc.0),
                    _mm256_fmadd_ps(self.1, a.1, acc.1),
                )
            }
        }
        #[inline(always)]
        unsafe fn to_array(self) -> [f32; LANES] {
            unsafe {
                let mut r = [0.0; LANES];
                self.store(r.as_mut_ptr());
                r
            }
        }
    }

    /// One AVX-512 register.
    #[derive(Clone, Copy)]
    pub struct Avx512(__m512);

    impl V16 for Avx512 {
        #[inline(always)]
        unsafe fn zero() -> Self {
            unsafe { Avx512(_mm512_setzero_ps()) }
        }
        #[inline(always)]
        unsafe fn splat(x: f32) -> Self {
            unsafe { Avx512(_mm512_set1_ps(x)) }
        }
        #[inline(always)]
        unsafe fn load(p: *const f32) -> Self {
            unsafe { Avx512(_mm512_loadu_ps(p)) }
        }
        #[inline(always)]
        unsafe fn load_first(p: *const f32, n: usize) -> Self {
            unsafe {
                let mask: __mmask16 = if n >= LANES {
                    0xffff
                } else {
                    ((1u32 << n) - 1) as u16
                };
                Avx512(_mm512_maskz_loadu_ps(mask, p))
            }
        }
        #[inline(always)]
        unsafe fn store(self, p: *mut f32) {
            unsafe { _mm512_storeu_ps(p, self.0) }
        }
        #[inline(always)]
        unsafe fn mul_add(self, a: Self, acc: Self) -> Self {
            unsafe { Avx512(_mm512_fmadd_ps(self.0, a.0, acc.0)) }
        }
        #[inline(always)]
        unsafe fn to_array(self) -> [f32; LANES] {
            unsafe {
                let mut r = [0.0; LANES];
                self.store(r.as_mut_ptr());
                r
            }
        }
    }
}
