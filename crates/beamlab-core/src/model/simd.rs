//! The step's two hot loops, compiled twice: the product of a readout's
//! rows with the state (`readout`), and the block step of a block
//! propagator (`block_propagator`). Each is
//! plain element-wise Rust, built once for the baseline x86-64 (SSE2, two
//! lanes) and once inside a function that enables AVX2 (four lanes); the
//! version is chosen per call from the CPU's feature flags, which the
//! standard library caches. Both versions do the same multiplies and adds
//! in the same order (Rust never fuses them into FMAs), so they give the
//! same bits; only the speed differs (the benchmark's closed loop with an
//! observer, planar n = 6: 94 µs per simulated second with AVX2, 115 µs
//! without, on a 2-core Xeon VM).
//!
//! This is the crate's one `unsafe`: calling a function compiled for AVX2,
//! which is sound exactly when the CPU has AVX2, checked just before.

#![allow(unsafe_code)]

/// Rows per block of a readout.
pub const LANES: usize = 4;

/// True when the running CPU has AVX2 (always false off x86-64).
#[inline]
fn avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// `out` ← rows · state, the rows stored in blocks of [`LANES`], each
/// block column by column (`cols` columns); `out` holds whole blocks.
pub fn read_rows(blocks: &[[f64; LANES]], cols: usize, state: &[f64], out: &mut [f64]) {
    #[cfg(target_arch = "x86_64")]
    if avx2() {
        // SAFETY: the CPU has AVX2 (checked just above)
        unsafe { read_rows_avx2(blocks, cols, state, out) };
        return;
    }
    read_rows_body(blocks, cols, state, out);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn read_rows_avx2(blocks: &[[f64; LANES]], cols: usize, state: &[f64], out: &mut [f64]) {
    read_rows_body(blocks, cols, state, out);
}

/// A block's sums stay in registers while the state streams past, in four
/// partial sums over every fourth column: one running sum would wait on
/// each add's latency (4 cycles) at every column.
#[inline(always)]
fn read_rows_body(blocks: &[[f64; LANES]], cols: usize, state: &[f64], out: &mut [f64]) {
    const PARTS: usize = 4;
    for (block, out) in blocks.chunks_exact(cols).zip(out.chunks_exact_mut(LANES)) {
        let mut sum = [[0.0; LANES]; PARTS];
        let (m4, s4) = (block.chunks_exact(PARTS), state[..cols].chunks_exact(PARTS));
        let (m_rest, s_rest) = (m4.remainder(), s4.remainder());
        for (m, s) in m4.zip(s4) {
            for p in 0..PARTS {
                for l in 0..LANES {
                    sum[p][l] += m[p][l] * s[p];
                }
            }
        }
        for (m, &s) in m_rest.iter().zip(s_rest) {
            for l in 0..LANES {
                sum[0][l] += m[l] * s;
            }
        }
        for l in 0..LANES {
            out[l] = (sum[0][l] + sum[1][l]) + (sum[2][l] + sum[3][l]);
        }
    }
}

/// Which of a block propagator's coefficient rows is which: each row
/// holds one entry for every block k (`coef[row * half + k]`). Block k is
/// [[A, B], [C, D]] on (first[k], second[k]); LEVEL and SLOPE are the input
/// level's and increment's gains on the first of the pair, the `_SECOND`
/// ones on the second.
pub mod coef {
    /// Top-left entries.
    pub const A: usize = 0;
    /// Top-right entries.
    pub const B: usize = 1;
    /// Bottom-left entries.
    pub const C: usize = 2;
    /// Bottom-right entries.
    pub const D: usize = 3;
    /// The level's gain on the first of each pair...
    pub const LEVEL: usize = 4;
    /// ...and on the second.
    pub const LEVEL_SECOND: usize = 5;
    /// The increment's gain on the first of each pair...
    pub const SLOPE: usize = 6;
    /// ...and on the second.
    pub const SLOPE_SECOND: usize = 7;
    /// Rows in all.
    pub const ROWS: usize = 8;
}

/// (out_first, out_second) ← the blocks on (first, second) plus the input
/// terms, for `u` = (u₀, u₁ − u₀); `coef` holds [`coef::ROWS`] rows of
/// `out_first.len()` entries.
pub fn block_step(
    coef: &[f64],
    first: &[f64],
    second: &[f64],
    u: (f64, f64),
    out_first: &mut [f64],
    out_second: &mut [f64],
) {
    #[cfg(target_arch = "x86_64")]
    if avx2() {
        // SAFETY: the CPU has AVX2 (checked just above)
        unsafe { block_step_avx2(coef, first, second, u, out_first, out_second) };
        return;
    }
    block_step_body(coef, first, second, u, out_first, out_second);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn block_step_avx2(
    coef: &[f64],
    first: &[f64],
    second: &[f64],
    u: (f64, f64),
    out_first: &mut [f64],
    out_second: &mut [f64],
) {
    block_step_body(coef, first, second, u, out_first, out_second);
}

/// Every slice cut to one length, so the loop runs without bounds checks
/// and vectorises over the blocks.
#[inline(always)]
fn block_step_body(
    coef: &[f64],
    first: &[f64],
    second: &[f64],
    (u0, du): (f64, f64),
    out_first: &mut [f64],
    out_second: &mut [f64],
) {
    let h = out_first.len();
    let row = |r: usize| &coef[r * h..(r + 1) * h];
    let (a, b, c, d) = (row(coef::A), row(coef::B), row(coef::C), row(coef::D));
    let (l1, l2) = (row(coef::LEVEL), row(coef::LEVEL_SECOND));
    let (s1, s2) = (row(coef::SLOPE), row(coef::SLOPE_SECOND));
    let (x, y, out_second) = (&first[..h], &second[..h], &mut out_second[..h]);
    for k in 0..h {
        out_first[k] = a[k] * x[k] + b[k] * y[k] + l1[k] * u0 + s1[k] * du;
        out_second[k] = c[k] * x[k] + d[k] * y[k] + l2[k] * u0 + s2[k] * du;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// With AVX2 or without, the same bits.
    #[test]
    fn both_versions_give_the_same_bits() {
        let cols = 28;
        let blocks: Vec<[f64; LANES]> = (0..3 * cols)
            .map(|j| [0, 1, 2, 3].map(|l| ((j * 7 + l * 13) % 29) as f64 * 0.31 - 4.4))
            .collect();
        let state: Vec<f64> = (0..cols).map(|j| (j as f64 * 0.7).sin() * 1e-3).collect();
        let (mut plain, mut picked) = ([0.0; 12], [0.0; 12]);
        read_rows_body(&blocks, cols, &state, &mut plain);
        read_rows(&blocks, cols, &state, &mut picked);
        assert_eq!(plain.map(f64::to_bits), picked.map(f64::to_bits));

        let v: Vec<f64> = (0..14).map(|k| (k as f64 * 1.3).cos()).collect();
        let coefs: Vec<f64> = (0..coef::ROWS * 14)
            .map(|i| ((i * 11) % 17) as f64 * 0.1 - 0.8)
            .collect();
        let (mut p1, mut p2, mut q1, mut q2) = ([0.0; 14], [0.0; 14], [0.0; 14], [0.0; 14]);
        block_step_body(&coefs, &v, &state[..14], (0.3, -0.02), &mut p1, &mut p2);
        block_step(&coefs, &v, &state[..14], (0.3, -0.02), &mut q1, &mut q2);
        assert_eq!(p1.map(f64::to_bits), q1.map(f64::to_bits));
        assert_eq!(p2.map(f64::to_bits), q2.map(f64::to_bits));
    }
}
