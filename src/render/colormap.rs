//! Colour maps for the beam: a diverging blue–grey–red map for signed values
//! (strain: compression blue, tension red) and its upper half for magnitudes.

/// Linear-RGB colour of `v` in [−1, 1] (clamped): blue at −1, light grey at 0, red at +1.
pub fn diverging(v: f32) -> [f32; 3] {
    const NEG: [f32; 3] = [0.10, 0.25, 0.85];
    const MID: [f32; 3] = [0.70, 0.72, 0.75];
    const POS: [f32; 3] = [0.85, 0.12, 0.08];
    let v = if v.is_finite() {
        v.clamp(-1.0, 1.0)
    } else {
        0.0
    };
    let (a, b, t) = if v < 0.0 {
        (MID, NEG, -v)
    } else {
        (MID, POS, v)
    };
    // ease so small values are already distinguishable from zero
    let t = t.sqrt();
    [
        a[0] + (b[0] - a[0]) * t,
        a[1] + (b[1] - a[1]) * t,
        a[2] + (b[2] - a[2]) * t,
    ]
}

/// The sRGB transfer function: a linear channel value (0..1) as stored in an
/// 8-bit sRGB pixel (0..1). The shader has its twin for plain 8-bit targets.
pub fn srgb_from_linear(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_and_middle() {
        assert_eq!(diverging(0.0), [0.70, 0.72, 0.75]);
        assert!(diverging(1.0)[0] > 0.8 && diverging(-1.0)[2] > 0.8);
        assert_eq!(diverging(5.0), diverging(1.0));
        assert_eq!(diverging(f32::NAN), diverging(0.0));
    }
}
