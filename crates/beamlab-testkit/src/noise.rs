//! Seeded noise for the tests' generators: a 64-bit linear congruential
//! generator (Knuth's MMIX constants), its top 53 bits as a uniform draw,
//! and the sum of twelve uniforms less six as a normal one (near enough for
//! a sensor's noise, and the same on every machine).

/// A seeded source of noise.
pub struct Noise(u64);

impl Noise {
    /// Noise from `seed`: the same seed, the same draws.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// A uniform draw in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A draw of unit variance about 0, near enough normal.
    pub fn normal(&mut self) -> f64 {
        (0..12).map(|_| self.uniform()).sum::<f64>() - 6.0
    }
}

#[cfg(test)]
mod tests {
    use super::Noise;

    #[test]
    fn its_draws_have_the_moments_of_a_unit_normal() {
        let mut n = Noise::new(5);
        let x: Vec<f64> = (0..100_000).map(|_| n.normal()).collect();
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / x.len() as f64;
        assert!(
            mean.abs() < 0.01 && (var - 1.0).abs() < 0.02,
            "{mean} {var}"
        );
        let (mut a, mut b) = (Noise::new(9), Noise::new(9));
        assert_eq!(a.uniform(), b.uniform(), "the same seed, the same draws");
    }
}
