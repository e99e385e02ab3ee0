//! Rows on a propagated state, read as one product: a dense core's y and ẏ
//! on demand, or the few values each of its steps needs. The rows are
//! stored in blocks of [`LANES`], each block column by column, so a block's
//! sums stay in registers while the state streams past and the product
//! vectorises (`simd`).

use nalgebra::DMatrix;

use super::simd;

pub use super::simd::LANES;

/// A matrix of rows to read a state through.
#[derive(Debug, Clone)]
pub struct Readout {
    blocks: Vec<[f64; LANES]>,
    cols: usize,
}

impl Readout {
    /// The readout of `rows` (one row per value, one column per state).
    pub fn new(rows: &DMatrix<f64>) -> Self {
        let (r, cols) = rows.shape();
        let mut blocks = vec![[0.0; LANES]; r.div_ceil(LANES) * cols];
        for i in 0..r {
            for j in 0..cols {
                blocks[(i / LANES) * cols + j][i % LANES] = rows[(i, j)];
            }
        }
        Self { blocks, cols }
    }

    /// How many values a read gives: the rows rounded up to whole blocks.
    pub fn len(&self) -> usize {
        self.blocks.len() / self.cols.max(1) * LANES
    }

    /// True when there are no rows.
    pub fn is_empty(&self) -> bool {
        self.blocks.is_empty()
    }

    /// `out` ← rows · state; `out` holds [`Readout::len`] values.
    pub fn read(&self, state: &[f64], out: &mut [f64]) {
        simd::read_rows(&self.blocks, self.cols, state, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The readout is the matrix product.
    #[test]
    fn the_readout_is_the_matrix_product() {
        let rows = DMatrix::from_fn(11, 28, |i, j| ((i * 31 + j * 17) % 23) as f64 * 0.37 - 3.1);
        let state: Vec<f64> = (0..28).map(|j| (j as f64 * 0.7).sin() * 1e-3).collect();
        let mut out = [0.0; 12];
        Readout::new(&rows).read(&state, &mut out);
        let want = &rows * nalgebra::DVector::from_column_slice(&state);
        for i in 0..11 {
            assert!((out[i] - want[i]).abs() < 1e-15, "row {i}");
        }
    }
}
