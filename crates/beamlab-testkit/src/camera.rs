//! An independent camera for the tracking tests: it films a synthetic
//! beam, written here from closed forms and nothing of beamlab's (not its
//! renderer, not its models): markers on a decaying two-mode oscillation
//! drawn by supersampling (4 × 4 samples a pixel), with motion blur (the
//! exposure sampled), rolling-shutter skew (each row exposed later than the
//! one above), perspective (the path curves), a camera that sways, mains
//! flicker, sensor noise, and JPEG's artefacts when saved as JPEG. The truth
//! of every frame is known: `centre(k, t)` is marker k's centre (px).

use std::f64::consts::TAU;
use std::path::Path;

use rayon::prelude::*;

/// One marker: where it rests (px), its radius (px), its colour, and the
/// share of the tip's motion it makes (0: on the clamp).
#[derive(Clone, Copy)]
pub struct Dot {
    /// Where it rests (px, image axes).
    pub rest: (f64, f64),
    /// Its radius (px).
    pub radius: f64,
    /// Its colour (RGB, levels of 255).
    pub colour: [f64; 3],
    /// The share of the tip's motion it makes (0: on the clamp, 1: at the
    /// tip).
    pub share: f64,
}

/// A thin dark beam clamped at `root` (px), `length` px long to the
/// right, `width` px thick; its tip moves with the oscillation.
#[derive(Clone, Copy)]
pub struct Beam {
    /// Where it is clamped (px, image axes).
    pub root: (f64, f64),
    /// Its length to the right (px).
    pub length: f64,
    /// Its thickness (px).
    pub width: f64,
}

/// What the beam's centreline takes of an instant: the camera's sway
/// (px) and the tip's motion (px).
#[derive(Clone, Copy)]
struct Moment {
    sway: (f64, f64),
    tip: f64,
}

/// What the camera films and how.
#[derive(Clone)]
pub struct Shot {
    /// The frame's width (px).
    pub width: usize,
    /// The frame's height (px).
    pub height: usize,
    /// Frames per second.
    pub fps: f64,
    /// (f Hz, ζ, amplitude px, phase rad) of each mode, in the tip's
    /// motion across the frame (x).
    pub modes: Vec<(f64, f64, f64, f64)>,
    /// The markers.
    pub dots: Vec<Dot>,
    /// A beam drawn without markers, if any.
    pub beam: Option<Beam>,
    /// Perspective: the path bends by this many px of y per px² of x.
    pub curve: f64,
    /// Exposure (s): motion blur.
    pub exposure_s: f64,
    /// Rolling shutter: the last row is read this long after the first (s).
    pub readout_s: f64,
    /// The camera sways by this much (px).
    pub sway_px: f64,
    /// Lighting flicker at 100 Hz, relative amplitude.
    pub flicker: f64,
    /// Sensor noise (σ, levels of 255).
    pub noise: f64,
    /// The hub (clamp and beam together) moves this far across the frame
    /// (px), smoothly from 0.5 to 1 s.
    pub hub_move_px: f64,
    /// The noise generator's seed.
    pub seed: u64,
}

impl Shot {
    /// A clean 400 × 300 clip at 240 fps of one red sticker near the tip.
    pub fn clean() -> Self {
        Self {
            width: 400,
            height: 300,
            fps: 240.0,
            modes: vec![(3.2, 0.015, 30.0, 0.3), (20.1, 0.008, 3.0, 1.1)],
            dots: vec![Dot {
                rest: (200.3, 120.7),
                radius: 6.0,
                colour: [215.0, 35.0, 40.0],
                share: 1.0,
            }],
            beam: None,
            curve: 0.0,
            exposure_s: 0.0,
            readout_s: 0.0,
            sway_px: 0.0,
            flicker: 0.0,
            noise: 0.0,
            hub_move_px: 0.0,
            seed: 7,
        }
    }

    /// The clean shot with a second red sticker on the clamp (it does
    /// not move with the beam): the clip the clamp is found in.
    pub fn with_clamp() -> Self {
        let mut s = Self::clean();
        s.dots.push(Dot {
            rest: (205.0, 262.0),
            radius: 6.0,
            colour: [210.0, 40.0, 36.0],
            share: 0.0,
        });
        s
    }

    /// The tip's motion across the frame at `t` (px).
    pub fn tip(&self, t: f64) -> f64 {
        self.modes
            .iter()
            .map(|&(f, z, a, p)| {
                let w = TAU * f;
                a * (-z * w * t).exp() * (w * (1.0 - z * z).sqrt() * t + p).cos()
            })
            .sum()
    }

    /// The camera's sway at `t` (px): slow, as a hand-held tripod's.
    pub fn sway(&self, t: f64) -> (f64, f64) {
        (
            self.sway_px * (TAU * 0.7 * t).sin(),
            self.sway_px * (TAU * 1.1 * t + 0.4).cos(),
        )
    }

    /// The hub's move at `t` (px): a smoothstep from 0.5 to 1 s.
    pub fn hub(&self, t: f64) -> f64 {
        let s = ((t - 0.5) / 0.5).clamp(0.0, 1.0);
        self.hub_move_px * s * s * (3.0 - 2.0 * s)
    }

    /// Marker `k`'s centre at `t` (px, image axes).
    pub fn centre(&self, k: usize, t: f64) -> (f64, f64) {
        let d = &self.dots[k];
        let x = d.share * self.tip(t);
        let (sx, sy) = self.sway(t);
        (
            d.rest.0 + x + sx + self.hub(t),
            d.rest.1 + self.curve * x * x + sy,
        )
    }

    /// The beam's centreline y at x (px) at `t`, and whether x is on it.
    /// (`at_t` is what it takes of `t`: the sway and the tip, `moment`.)
    fn beam_y(b: &Beam, x: f64, at_t: Moment) -> Option<f64> {
        let Moment {
            sway: (sx, sy),
            tip,
        } = at_t;
        let s = x - b.root.0 - sx;
        (0.0..=b.length).contains(&s).then(|| {
            let xi = s / b.length;
            b.root.1 + sy + tip * 0.5 * xi * xi * (3.0 - xi)
        })
    }

    /// The camera's sway and the tip's motion at `t`: all the beam's
    /// centreline takes of the time, worked out once for a row of samples
    /// (every sample of a row is read at the same instant).
    fn moment(&self, t: f64) -> Moment {
        Moment {
            sway: self.sway(t),
            tip: self.tip(t),
        }
    }

    /// The frame exposed from `t` (s): RGB bytes.
    pub fn frame(&self, index: u64, t: f64) -> Vec<u8> {
        let (w, h) = (self.width, self.height);
        let light = 1.0 + self.flicker * (TAU * 100.0 * t).sin();
        let mut img = vec![0.0f64; w * h * 3];
        for y in 0..h {
            for x in 0..w {
                // a wall: a gradient and a fixed faint texture
                let tex = ((x * 7919 + y * 104_729) % 13) as f64 - 6.0;
                let base = [
                    200.0 + 0.05 * y as f64 + tex,
                    196.0 + tex,
                    188.0 - 0.03 * x as f64 + tex,
                ];
                for c in 0..3 {
                    img[(y * w + x) * 3 + c] = base[c];
                }
            }
        }
        let blur = if self.exposure_s > 0.0 { 4 } else { 1 };
        let row_time = |py: f64| t + self.readout_s * py / h as f64;
        let mut paint = |x: usize, y: usize, cover: f64, colour: [f64; 3]| {
            for c in 0..3 {
                let v = &mut img[(y * w + x) * 3 + c];
                *v = (1.0 - cover) * *v + cover * colour[c];
            }
        };
        for (k, d) in self.dots.iter().enumerate() {
            let (cx, cy) = self.centre(k, row_time(d.rest.1));
            let speed: f64 = self.modes.iter().map(|m| TAU * m.0 * m.2.abs()).sum();
            let reach = d.radius + 3.0 + self.sway_px + (self.exposure_s + self.readout_s) * speed;
            let (x0, x1) = (
                (cx - reach).max(0.0) as usize,
                ((cx + reach) as usize).min(w - 1),
            );
            let (y0, y1) = (
                (cy - reach).max(0.0) as usize,
                ((cy + reach) as usize).min(h - 1),
            );
            for y in y0..=y1 {
                // the marker's centre at each sample row's instant, for
                // each slice of the exposure: the same for every pixel of
                // the row
                let centres: Vec<[(f64, f64); 4]> = (0..blur)
                    .map(|b| {
                        std::array::from_fn(|sy| {
                            let py = y as f64 + (sy as f64 + 0.5) / 4.0;
                            let tt =
                                row_time(py) + self.exposure_s * (b as f64 + 0.5) / blur as f64;
                            self.centre(k, tt)
                        })
                    })
                    .collect();
                for x in x0..=x1 {
                    let mut inside = 0usize;
                    for row in &centres {
                        for (sy, &(mx, my)) in row.iter().enumerate() {
                            let py = y as f64 + (sy as f64 + 0.5) / 4.0;
                            for sx in 0..4 {
                                let px = x as f64 + (sx as f64 + 0.5) / 4.0;
                                if (px - mx).powi(2) + (py - my).powi(2) <= d.radius * d.radius {
                                    inside += 1;
                                }
                            }
                        }
                    }
                    let cover = inside as f64 / (16 * blur) as f64;
                    if cover > 0.0 {
                        paint(x, y, cover, d.colour);
                    }
                }
            }
        }
        if let Some(b) = self.beam {
            let amp: f64 = self.modes.iter().map(|m| m.2.abs()).sum();
            let (y0, y1) = (
                (b.root.1 - amp - b.width - 4.0).max(0.0) as usize,
                ((b.root.1 + amp + b.width + 4.0) as usize).min(h - 1),
            );
            let x1 = ((b.root.0 + b.length + 4.0) as usize).min(w - 1);
            for y in y0..=y1 {
                let rows: [Moment; 4] = std::array::from_fn(|sy| {
                    self.moment(row_time(y as f64 + (sy as f64 + 0.5) / 4.0))
                });
                for x in 0..=x1 {
                    let mut inside = 0usize;
                    for (sy, at_t) in rows.iter().enumerate() {
                        let py = y as f64 + (sy as f64 + 0.5) / 4.0;
                        for sx in 0..4 {
                            let px = x as f64 + (sx as f64 + 0.5) / 4.0;
                            if Self::beam_y(&b, px, *at_t)
                                .is_some_and(|c| (py - c).abs() <= 0.5 * b.width)
                            {
                                inside += 1;
                            }
                        }
                    }
                    if inside > 0 {
                        paint(x, y, inside as f64 / 16.0, [35.0, 32.0, 30.0]);
                    }
                }
            }
        }
        let mut rng = self.seed.wrapping_mul(6_364_136_223_846_793_005)
            ^ index.wrapping_mul(1_442_695_040_888_963_407);
        let mut uniform = || {
            // xorshift64*
            rng ^= rng >> 12;
            rng ^= rng << 25;
            rng ^= rng >> 27;
            ((rng.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        img.iter()
            .map(|v| {
                // the sum of four uniforms: near enough a Gaussian, and cheap
                let n = if self.noise > 0.0 {
                    self.noise * (uniform() + uniform() + uniform() + uniform() - 2.0) * 3f64.sqrt()
                } else {
                    0.0
                };
                (v * light + n).round().clamp(0.0, 255.0) as u8
            })
            .collect()
    }

    /// The frames' times (s): every `1/fps`, but those in `dropped`.
    pub fn times(&self, frames: usize, dropped: &[usize]) -> Vec<(u64, f64)> {
        (0..frames)
            .filter(|k| !dropped.contains(k))
            .map(|k| (k as u64, k as f64 / self.fps))
            .collect()
    }

    /// Films `frames` frames (but `dropped`) into `dir` as PNG or JPEG
    /// (quality `jpeg`), named with their time in ms; the times written.
    pub fn film(&self, dir: &Path, frames: usize, dropped: &[usize], jpeg: Option<u8>) -> Vec<f64> {
        std::fs::create_dir_all(dir).unwrap();
        let times = self.times(frames, dropped);
        times.par_iter().for_each(|&(k, t)| {
            let rgb = self.frame(k, t);
            let img =
                image::RgbImage::from_raw(self.width as u32, self.height as u32, rgb).unwrap();
            match jpeg {
                Some(q) => {
                    let path = dir.join(format!("frame_{k:05}_{:.3}ms.jpg", 1e3 * t));
                    let file = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
                    image::codecs::jpeg::JpegEncoder::new_with_quality(file, q)
                        .encode_image(&img)
                        .unwrap();
                }
                None => img
                    .save(dir.join(format!("frame_{k:05}_{:.3}ms.png", 1e3 * t)))
                    .unwrap(),
            }
        });
        times.iter().map(|p| p.1).collect()
    }
}
