//! An orbit camera shared by the window and headless renders (world Z is up).

use glam::{Mat4, Vec3};

pub use crate::scene::CameraPreset;

/// Orbit camera: a target, a distance and two angles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Point looked at (m).
    pub target: Vec3,
    /// Distance from the target (m).
    pub distance_m: f32,
    /// Azimuth about Z (rad), 0 looks along +Y.
    pub yaw_rad: f32,
    /// Elevation (rad), positive looks down.
    pub pitch_rad: f32,
    /// Vertical field of view (rad).
    pub fovy_rad: f32,
}

impl Camera {
    /// A preset framing a beam of length `length_m` standing at the origin.
    pub fn preset(preset: CameraPreset, length_m: f32, axis_sign: f32) -> Self {
        let (yaw, pitch) = match preset {
            CameraPreset::Iso => (-0.6, 0.45),
            CameraPreset::Front => (0.0, 0.08),
            CameraPreset::Side => (std::f32::consts::FRAC_PI_2, 0.08),
            CameraPreset::Top => (0.0, 1.5),
        };
        Self {
            target: Vec3::new(0.0, 0.0, 0.45 * length_m * axis_sign),
            distance_m: 2.6 * length_m,
            yaw_rad: yaw,
            pitch_rad: pitch,
            fovy_rad: 40f32.to_radians(),
        }
    }

    /// Moves the camera along its line of sight and sideways, keeping its
    /// angles, so that `points` (world m) fill `fill` of the view's width
    /// and height (whichever binds) and their middle sits at `centre`
    /// (normalised device x, y in −1…1): presentation mode frames the beams
    /// and rails this way, beside its readouts.
    pub fn fit(&mut self, points: &[Vec3], aspect: f32, fill: [f32; 2], centre: [f32; 2]) {
        if points.is_empty() {
            return;
        }
        let (lo, hi) = points
            .iter()
            .fold((points[0], points[0]), |(l, h), p| (l.min(*p), h.max(*p)));
        self.target = 0.5 * (lo + hi);
        for _ in 0..12 {
            // the screen's right and up as world directions (look_at_rh's)
            let forward = (self.target - self.eye()).normalize();
            let world_up = if self.pitch_rad.abs() > 1.45 {
                Vec3::Y
            } else {
                Vec3::Z
            };
            let right = forward.cross(world_up).normalize();
            let up = right.cross(forward);
            let m = self.clip_from_world(aspect.max(1e-3));
            let ndc: Vec<glam::Vec2> = points
                .iter()
                .map(|p| m * p.extend(1.0))
                .filter(|c| c.w > 0.0)
                .map(|c| glam::Vec2::new(c.x / c.w, c.y / c.w))
                .collect();
            if ndc.is_empty() {
                return;
            }
            let (nlo, nhi) = ndc
                .iter()
                .fold((ndc[0], ndc[0]), |(l, h), p| (l.min(*p), h.max(*p)));
            // the span as a fraction of the view (NDC spans 2), against
            // the share asked for
            let span = (nhi - nlo) / 2.0 / glam::Vec2::from(fill);
            if span.max_element() <= 0.0 {
                return;
            }
            self.distance_m *= span.max_element();
            // slide the target so the points' middle lands on `centre`
            let mid = 0.5 * (nlo + nhi);
            let half_h = self.distance_m * (0.5 * self.fovy_rad).tan();
            let off = glam::Vec2::new(centre[0], centre[1]) - mid;
            self.target -= right * off.x * half_h * aspect + up * off.y * half_h;
        }
    }

    /// Eye position (m).
    pub fn eye(&self) -> Vec3 {
        let (sy, cy) = self.yaw_rad.sin_cos();
        let (sp, cp) = self.pitch_rad.sin_cos();
        self.target + self.distance_m * Vec3::new(sy * cp, -cy * cp, sp)
    }

    /// clip_from_world for an aspect ratio width/height.
    pub fn clip_from_world(&self, aspect: f32) -> Mat4 {
        let eye = self.eye();
        let up = if self.pitch_rad.abs() > 1.45 {
            Vec3::Y
        } else {
            Vec3::Z
        };
        let view = Mat4::look_at_rh(eye, self.target, up);
        let near = (self.distance_m * 0.01).max(1e-4);
        let proj = Mat4::perspective_rh(
            self.fovy_rad,
            aspect.max(1e-3),
            near,
            self.distance_m * 50.0,
        );
        proj * view
    }

    /// Pixel position (x right, y down) of a world point in a width×height image.
    pub fn project(&self, world: Vec3, width: u32, height: u32) -> Option<(f32, f32)> {
        let clip = self.clip_from_world(width as f32 / height as f32) * world.extend(1.0);
        if clip.w <= 0.0 {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        Some((
            (ndc.x * 0.5 + 0.5) * width as f32,
            (0.5 - ndc.y * 0.5) * height as f32,
        ))
    }

    /// The point of the horizontal plane z = `z_m` under the pixel (x right,
    /// y down) of a width×height image, if the ray through it meets the plane
    /// in front of the camera: what the user points at when dragging the hub.
    pub fn pick_plane_z(
        &self,
        x: f32,
        y: f32,
        width: u32,
        height: u32,
        z_m: f32,
    ) -> Option<glam::Vec2> {
        let inv = self
            .clip_from_world(width as f32 / height.max(1) as f32)
            .inverse();
        let ndc = glam::Vec2::new(
            2.0 * x / width.max(1) as f32 - 1.0,
            1.0 - 2.0 * y / height.max(1) as f32,
        );
        let near = inv.project_point3(ndc.extend(0.0));
        let far = inv.project_point3(ndc.extend(1.0));
        let d = far - near;
        if d.z.abs() < 1e-9 {
            return None;
        }
        let s = (z_m - near.z) / d.z;
        (s > 0.0 && s.is_finite()).then(|| (near + d * s).truncate())
    }

    /// Orbits by pixel drags.
    pub fn orbit(&mut self, dx: f32, dy: f32) {
        self.yaw_rad -= dx * 0.008;
        self.pitch_rad = (self.pitch_rad + dy * 0.008).clamp(-1.5, 1.55);
    }

    /// Pans the target by pixel drags, scaled with the distance.
    pub fn pan(&mut self, dx: f32, dy: f32) {
        let (sy, cy) = self.yaw_rad.sin_cos();
        let right = Vec3::new(cy, sy, 0.0);
        let up = Vec3::Z;
        let s = self.distance_m * 0.0015;
        self.target += (-dx * right + dy * up) * s;
    }

    /// Zooms by wheel steps (positive = closer).
    pub fn zoom(&mut self, steps: f32) {
        self.distance_m =
            (self.distance_m * (1.0 - 0.1 * steps).clamp(0.5, 1.5)).clamp(0.02, 100.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn picking_inverts_projection_on_the_hub_plane() {
        for preset in [CameraPreset::Iso, CameraPreset::Front, CameraPreset::Side] {
            let cam = Camera::preset(preset, 0.45, 1.0);
            for world in [Vec3::new(0.0, 0.0, 0.0), Vec3::new(0.07, -0.03, 0.0)] {
                let (px, py) = cam.project(world, 800, 600).unwrap();
                if let Some(p) = cam.pick_plane_z(px, py, 800, 600, 0.0) {
                    assert!(
                        (p - world.truncate()).length() < 1e-4,
                        "{preset:?} {p} {world}"
                    );
                } else {
                    // only a view that looks along the plane cannot pick it
                    assert_eq!(preset, CameraPreset::Front, "{preset:?}");
                }
            }
        }
    }
}

#[cfg(test)]
mod fit_tests {
    use super::*;

    #[test]
    fn fitted_points_fill_the_asked_share_where_asked() {
        let mut c = Camera::preset(CameraPreset::Iso, 0.45, 1.0);
        let pts = [
            Vec3::new(-0.1, 0.0, 0.0),
            Vec3::new(0.1, 0.2, 0.0),
            Vec3::new(0.0, 0.1, 0.45),
        ];
        let aspect = 16.0 / 9.0;
        c.fit(&pts, aspect, [0.9, 0.7], [0.2, 0.0]);
        let m = c.clip_from_world(aspect);
        let ndc: Vec<glam::Vec2> = pts
            .iter()
            .map(|p| {
                let q = m * p.extend(1.0);
                glam::Vec2::new(q.x / q.w, q.y / q.w)
            })
            .collect();
        let lo = ndc.iter().fold(ndc[0], |a, b| a.min(*b));
        let hi = ndc.iter().fold(ndc[0], |a, b| a.max(*b));
        let span = (hi - lo) / 2.0;
        // the height binds: 0.7 of it, the width within 0.9
        assert!((span.y - 0.7).abs() < 0.01 && span.x <= 0.9, "{span}");
        let mid = 0.5 * (lo + hi);
        assert!((mid - glam::Vec2::new(0.2, 0.0)).length() < 0.02, "{mid}");
    }
}
