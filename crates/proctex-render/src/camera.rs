//! A pinhole camera with look-at placement and ray differentials.
//!
//! Image coordinates: pixel `(i, j)` covers `[i, i+1) × [j, j+1)`, `j = 0` is the **top**
//! row. The film point `(sx, sy)` maps to the camera-space direction
//! `(ndc_x · tan(fov/2) · aspect, ndc_y · tan(fov/2), −1)` with
//! `ndc_x = 2 sx / w − 1`, `ndc_y = 1 − 2 sy / h`, `fov` the vertical field of view; the
//! camera looks down its −z axis (right-handed, +y up).
//!
//! Every camera ray carries two auxiliary rays offset by one pixel in x and in y (pbrt 4th
//! ed., §5.2.1 / §10.1.1 "Ray differentials"); with `n²` samples per pixel the offsets are
//! scaled by `1/n` so the footprint is that of one sample.
//!
//! ```
//! use proctex_render::{Camera, Vec3};
//! let cam = Camera::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::new(0.0, 1.0, 0.0), 40.0);
//! let r = cam.ray(32.0, 32.0, 64, 64, 1.0);
//! assert!((r.ray.dir - Vec3::new(0.0, 0.0, -1.0)).length() < 1e-12);
//! ```

use crate::math::{Ray, Vec3};

/// A pinhole camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Eye position.
    pub position: Vec3,
    /// Unit forward direction (the −z axis of camera space).
    pub forward: Vec3,
    /// Unit right direction (+x of camera space).
    pub right: Vec3,
    /// Unit up direction (+y of camera space).
    pub up: Vec3,
    /// Vertical field of view in degrees.
    pub fov_deg: f64,
}

/// A camera ray with its x and y differential rays.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraRay {
    /// The primary ray (unit direction).
    pub ray: Ray,
    /// The ray through the film point offset by `scale` pixels in x.
    pub rx: Ray,
    /// The ray through the film point offset by `scale` pixels in y (downwards).
    pub ry: Ray,
}

impl Camera {
    /// A camera at `eye` looking at `target`, with `up` giving the vertical, and a vertical
    /// field of view of `fov_deg` degrees. A degenerate `up` (parallel to the view) is
    /// replaced by +z or +x.
    #[must_use]
    pub fn look_at(eye: Vec3, target: Vec3, up: Vec3, fov_deg: f64) -> Camera {
        let mut forward = (target - eye).normalize();
        if forward.dot(forward) == 0.0 {
            forward = Vec3::new(0.0, 0.0, -1.0);
        }
        let mut right = forward.cross(up).normalize();
        if right.length() < 1e-9 {
            right = forward.cross(Vec3::new(0.0, 0.0, 1.0)).normalize();
            if right.length() < 1e-9 {
                right = forward.cross(Vec3::new(1.0, 0.0, 0.0)).normalize();
            }
        }
        let up = right.cross(forward);
        Camera {
            position: eye,
            forward,
            right,
            up,
            fov_deg,
        }
    }

    /// The direction through film point `(sx, sy)` of a `w × h` image (not normalised).
    #[must_use]
    pub fn direction(&self, sx: f64, sy: f64, w: usize, h: usize) -> Vec3 {
        let tan = libm::tan(self.fov_deg.to_radians() * 0.5);
        let aspect = w as f64 / h.max(1) as f64;
        let nx = (2.0 * sx / w as f64 - 1.0) * tan * aspect;
        let ny = (1.0 - 2.0 * sy / h as f64) * tan;
        self.forward + self.right * nx + self.up * ny
    }

    /// The ray through film point `(sx, sy)` with differentials offset by `scale` pixels.
    #[must_use]
    pub fn ray(&self, sx: f64, sy: f64, w: usize, h: usize, scale: f64) -> CameraRay {
        let d = self.direction(sx, sy, w, h).normalize();
        let dx = self.direction(sx + scale, sy, w, h).normalize();
        let dy = self.direction(sx, sy + scale, w, h).normalize();
        CameraRay {
            ray: Ray::new(self.position, d),
            rx: Ray::new(self.position, dx),
            ry: Ray::new(self.position, dy),
        }
    }
}
