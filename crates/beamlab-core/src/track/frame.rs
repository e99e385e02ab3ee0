//! One decoded video frame or image, as 8-bit RGB or as a video's own
//! YUV 4:2:0 planes (converted to RGB only where the tracker looks: a
//! 1080p frame converted whole costs more than decoding it), and the
//! region of it a tracker looks at.
//!
//! Pixels are addressed in the full frame's coordinates, x to the right and
//! y down, a pixel's centre at its index plus one half: a marker centred on
//! the pixel (10, 20) is at (10.5, 20.5).

/// How a frame's bytes hold its pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Layout {
    /// Three bytes a pixel, R, G, B, rows top to bottom.
    Rgb,
    /// A video's planes: Y (a byte a pixel), then U and V at half the
    /// width and height (rounded up).
    Yuv420 {
        /// Y, U and V span 0–255 (JPEG's, "pc" range), not 16–235 ("tv").
        full_range: bool,
        /// BT.709's colours (HD video), not BT.601's.
        bt709: bool,
    },
}

/// A decoded frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Width (px).
    pub width: usize,
    /// Height (px).
    pub height: usize,
    /// How `data` holds the pixels.
    pub layout: Layout,
    /// The pixels.
    pub data: Vec<u8>,
}

/// The bytes of a YUV 4:2:0 frame of `width` × `height` px.
pub fn yuv420_len(width: usize, height: usize) -> usize {
    width * height + 2 * width.div_ceil(2) * height.div_ceil(2)
}

impl Frame {
    /// A frame of RGB bytes.
    pub fn rgb(width: usize, height: usize, data: Vec<u8>) -> Self {
        debug_assert_eq!(data.len(), width * height * 3);
        Self {
            width,
            height,
            layout: Layout::Rgb,
            data,
        }
    }

    /// The pixel at (x, y) as RGB in 0–255.
    #[inline]
    pub fn rgb_at(&self, x: usize, y: usize) -> [f32; 3] {
        match self.layout {
            Layout::Rgb => {
                let i = (y * self.width + x) * 3;
                [
                    self.data[i] as f32,
                    self.data[i + 1] as f32,
                    self.data[i + 2] as f32,
                ]
            }
            Layout::Yuv420 { full_range, bt709 } => {
                let (cw, ch) = (self.width.div_ceil(2), self.height.div_ceil(2));
                let luma = self.data[y * self.width + x] as f32;
                let c = self.width * self.height + (y / 2) * cw + x / 2;
                let (u, v) = (
                    self.data[c] as f32 - 128.0,
                    self.data[c + cw * ch] as f32 - 128.0,
                );
                let (l, k) = if full_range {
                    (luma, 1.0)
                } else {
                    (1.164 * (luma - 16.0), 1.138)
                };
                let (rv, gu, gv, bu) = if bt709 {
                    (1.5748, 0.1873, 0.4681, 1.8556)
                } else {
                    (1.402, 0.3441, 0.7141, 1.772)
                };
                [
                    (l + k * rv * v).clamp(0.0, 255.0),
                    (l - k * (gu * u + gv * v)).clamp(0.0, 255.0),
                    (l + k * bu * u).clamp(0.0, 255.0),
                ]
            }
        }
    }

    /// The whole frame as RGB bytes (a picture of it: the sandbox's
    /// texture, the figure's frame).
    pub fn to_rgb8(&self) -> Vec<u8> {
        match self.layout {
            Layout::Rgb => self.data.clone(),
            Layout::Yuv420 { .. } => (0..self.width * self.height)
                .flat_map(|i| self.rgb_at(i % self.width, i / self.width).map(|v| v as u8))
                .collect(),
        }
    }

    /// The whole frame as a region.
    pub fn whole(&self) -> Roi {
        Roi {
            x: 0,
            y: 0,
            w: self.width,
            h: self.height,
        }
    }

    /// The mean luma (0–255) of a sparse grid over `roi`: the lighting's
    /// level, for flicker.
    pub fn mean_luma(&self, roi: Roi) -> f64 {
        let step = ((roi.w * roi.h) as f64 / 4096.0).sqrt().max(1.0) as usize;
        let (mut sum, mut n) = (0.0, 0usize);
        for y in (roi.y..roi.y + roi.h).step_by(step) {
            for x in (roi.x..roi.x + roi.w).step_by(step) {
                sum += luma(self.rgb_at(x, y)) as f64;
                n += 1;
            }
        }
        sum / n.max(1) as f64
    }
}

/// Rec. 601 luma of an RGB colour.
#[inline]
pub fn luma(c: [f32; 3]) -> f32 {
    0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2]
}

/// A rectangle of the frame (px): left, top, width, height.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Roi {
    /// Left edge (px).
    pub x: usize,
    /// Top edge (px).
    pub y: usize,
    /// Width (px).
    pub w: usize,
    /// Height (px).
    pub h: usize,
}

impl Roi {
    /// Parses `X,Y,W,H` (px).
    pub fn parse(s: &str) -> Option<Self> {
        let v: Vec<usize> = s
            .split(',')
            .map(|p| p.trim().parse().ok())
            .collect::<Option<_>>()?;
        match v[..] {
            [x, y, w, h] if w > 0 && h > 0 => Some(Self { x, y, w, h }),
            _ => None,
        }
    }

    /// This region clipped to a `width` × `height` frame, or `None` if it
    /// lies outside it.
    pub fn clip(self, width: usize, height: usize) -> Option<Self> {
        let x1 = (self.x + self.w).min(width);
        let y1 = (self.y + self.h).min(height);
        (self.x < x1 && self.y < y1).then(|| Self {
            x: self.x,
            y: self.y,
            w: x1 - self.x,
            h: y1 - self.y,
        })
    }

    /// The square of half-width `half` (px) around (`cx`, `cy`), clipped
    /// to `self`.
    pub fn around(self, cx: f64, cy: f64, half: f64) -> Option<Self> {
        let x0 = (cx - half).floor().max(self.x as f64) as usize;
        let y0 = (cy - half).floor().max(self.y as f64) as usize;
        let x1 = ((cx + half).ceil() as usize).min(self.x + self.w);
        let y1 = ((cy + half).ceil() as usize).min(self.y + self.h);
        (x0 + 2 < x1 && y0 + 2 < y1).then_some(Self {
            x: x0,
            y: y0,
            w: x1 - x0,
            h: y1 - y0,
        })
    }

    /// Says the region as the report and errors do.
    pub fn describe(&self) -> String {
        format!("{}×{} px at ({}, {})", self.w, self.h, self.x, self.y)
    }
}
