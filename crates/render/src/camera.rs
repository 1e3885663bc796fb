//! Perspective camera: animated pose, projection, and raster ↔ camera ↔ world mappings.
//!
//! Owns [`Camera`] (the animated description) and [`CameraFrame`] (its snapshot at one time `t`,
//! what the rasterizer and the shading code use).
//!
//! Conventions (all right-handed):
//! - **camera space**: eye at the origin, x right, y up, looking down −z. The *depth* of a point
//!   is its distance along the view axis, `depth = −z_camera` (positive in front of the eye).
//! - **raster space**: pixels, x right, y down, origin at the top-left corner of the image;
//!   pixel (i, j) covers [i, i+1) × [j, j+1), so its centre is (i + ½, j + ½).
//! - The vertical field of view `fov_y` spans the image height; the aspect ratio is W/H.
//!   With the focal length in pixels `f = H / (2·tan(fov_y/2))`:
//!   `x_r = W/2 + f·x_c/depth`, `y_r = H/2 − f·y_c/depth`, and inversely the camera-space ray
//!   through raster (x, y) has direction `((x − W/2)/f, −(y − H/2)/f, −1)`.
//! - The incident vector of shading is `I = P − E` with `E` = [`CameraFrame::eye`] (world space).
//!
//! Invariants: a [`CameraFrame`] always has a finite, orthonormal pose (scale is ignored: a
//! camera only rotates and translates), `near > 0`, and `0 < fov_y < 180°`.

use glam::{Mat3, Quat, Vec2, Vec3};

use crate::animation::Animated;
use crate::error::CameraError;
use crate::transform::Transform;

/// How the camera's pose varies with time.
#[derive(Debug, Clone)]
pub enum CameraPose {
    /// `world_from_camera` given directly (scale ignored).
    Transform(Animated<Transform>),
    /// Eye and target points animated separately, with a fixed world up vector.
    LookAt {
        /// Eye position E in world space.
        eye: Animated<Vec3>,
        /// Point the camera looks at.
        target: Animated<Vec3>,
        /// World up direction (need not be unit; must not be parallel to the view direction).
        up: Vec3,
    },
}

/// A perspective camera with an animated pose.
#[derive(Debug, Clone)]
pub struct Camera {
    pose: CameraPose,
    fov_y_deg: f32,
    width: u32,
    height: u32,
    near: f32,
}

/// Default near-plane distance (world units).
pub const DEFAULT_NEAR: f32 = 0.01;

impl Camera {
    /// A camera with the given pose, vertical field of view (degrees) and image size in pixels.
    pub fn new(
        pose: CameraPose,
        fov_y_deg: f32,
        width: u32,
        height: u32,
    ) -> Result<Self, CameraError> {
        if width == 0 || height == 0 {
            return Err(CameraError::EmptyImage { width, height });
        }
        if !(fov_y_deg.is_finite() && fov_y_deg > 0.0 && fov_y_deg < 180.0) {
            return Err(CameraError::BadFov(fov_y_deg));
        }
        Ok(Self {
            pose,
            fov_y_deg,
            width,
            height,
            near: DEFAULT_NEAR,
        })
    }

    /// A static camera at `eye` looking at `target` with world `up`.
    pub fn look_at(
        eye: Vec3,
        target: Vec3,
        up: Vec3,
        fov_y_deg: f32,
        width: u32,
        height: u32,
    ) -> Result<Self, CameraError> {
        // Validate the orientation once so a static camera cannot fail later.
        world_from_camera_look_at(eye, target, up)?;
        Self::new(
            CameraPose::LookAt {
                eye: Animated::Constant(eye),
                target: Animated::Constant(target),
                up,
            },
            fov_y_deg,
            width,
            height,
        )
    }

    /// Sets the near clipping plane distance (default [`DEFAULT_NEAR`]).
    pub fn with_near(mut self, near: f32) -> Result<Self, CameraError> {
        if !(near.is_finite() && near > 0.0) {
            return Err(CameraError::BadNear(near));
        }
        self.near = near;
        Ok(self)
    }

    /// The same camera for an image of `width × height` pixels (the field of view is kept
    /// vertical, so a wider image sees more to the sides).
    pub fn resized(&self, width: u32, height: u32) -> Result<Self, CameraError> {
        if width == 0 || height == 0 {
            return Err(CameraError::EmptyImage { width, height });
        }
        Ok(Self {
            width,
            height,
            ..self.clone()
        })
    }

    /// How the pose varies with time (what a scene writer writes out).
    pub fn pose(&self) -> &CameraPose {
        &self.pose
    }

    /// Image width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Image height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Vertical field of view in degrees.
    pub fn fov_y_deg(&self) -> f32 {
        self.fov_y_deg
    }

    /// The camera at time `t`; fails only when an animated look-at is degenerate at `t`.
    pub fn at(&self, t: f32) -> Result<CameraFrame, CameraError> {
        let world_from_camera = match &self.pose {
            CameraPose::Transform(a) => {
                let x = a.at(t);
                if !(x.rotation.is_finite() && x.translation.is_finite()) {
                    return Err(CameraError::DegenerateLookAt);
                }
                Transform::new(x.rotation, 1.0, x.translation)
            }
            CameraPose::LookAt { eye, target, up } => {
                world_from_camera_look_at(eye.at(t), target.at(t), *up)?
            }
        };
        let tan_half = (self.fov_y_deg.to_radians() * 0.5).tan();
        Ok(CameraFrame {
            world_from_camera,
            camera_from_world: world_from_camera.inverse(),
            width: self.width,
            height: self.height,
            focal_px: self.height as f32 / (2.0 * tan_half),
            near: self.near,
        })
    }
}

/// `world_from_camera` for an eye looking at `target`: camera −z towards the target, +y
/// as close to `up` as possible.
pub fn world_from_camera_look_at(
    eye: Vec3,
    target: Vec3,
    up: Vec3,
) -> Result<Transform, CameraError> {
    let forward = (target - eye).normalize_or_zero();
    let right = forward.cross(up).normalize_or_zero();
    if !eye.is_finite() || forward == Vec3::ZERO || right == Vec3::ZERO {
        return Err(CameraError::DegenerateLookAt);
    }
    let true_up = right.cross(forward);
    let rotation = Quat::from_mat3(&Mat3::from_cols(right, true_up, -forward)).normalize();
    Ok(Transform::new(rotation, 1.0, eye))
}

/// The camera frozen at one time: everything the rasterizer needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraFrame {
    /// Camera pose in the world (rotation + translation; scale 1).
    pub world_from_camera: Transform,
    /// Inverse of `world_from_camera`.
    pub camera_from_world: Transform,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Focal length in pixels, `H / (2·tan(fov_y/2))`.
    pub focal_px: f32,
    /// Near clipping plane distance (> 0).
    pub near: f32,
}

impl CameraFrame {
    /// The eye position E in world space (for `I = P − E`).
    pub fn eye(&self) -> Vec3 {
        self.world_from_camera.translation
    }

    /// Raster position of a camera-space point with depth `−p.z > 0`, and that depth.
    /// Points at or behind the eye give non-finite raster positions (clip before projecting).
    #[inline]
    pub fn raster_from_camera(&self, p: Vec3) -> (Vec2, f32) {
        let depth = -p.z;
        let inv = 1.0 / depth;
        let x = 0.5 * self.width as f32 + self.focal_px * p.x * inv;
        let y = 0.5 * self.height as f32 - self.focal_px * p.y * inv;
        (Vec2::new(x, y), depth)
    }

    /// Raster position and depth of a world-space point.
    pub fn raster_from_world(&self, p: Vec3) -> (Vec2, f32) {
        self.raster_from_camera(self.camera_from_world.transform_point(p))
    }

    /// Camera-space point at raster position `r` and the given depth (> 0).
    pub fn camera_from_raster(&self, r: Vec2, depth: f32) -> Vec3 {
        let d = self.camera_ray_direction(r);
        d * depth
    }

    /// Camera-space direction (z = −1, not normalized) of the ray through raster position `r`.
    pub fn camera_ray_direction(&self, r: Vec2) -> Vec3 {
        Vec3::new(
            (r.x - 0.5 * self.width as f32) / self.focal_px,
            -(r.y - 0.5 * self.height as f32) / self.focal_px,
            -1.0,
        )
    }

    /// World-space point at raster position `r` and the given depth.
    pub fn world_from_raster(&self, r: Vec2, depth: f32) -> Vec3 {
        self.world_from_camera
            .transform_point(self.camera_from_raster(r, depth))
    }

    /// World-space ray (origin E, unit direction) through raster position `r`.
    pub fn world_ray(&self, r: Vec2) -> (Vec3, Vec3) {
        let d = self
            .world_from_camera
            .transform_vector(self.camera_ray_direction(r));
        (self.eye(), d.normalize())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera() -> CameraFrame {
        Camera::look_at(Vec3::new(0.0, -5.0, 1.0), Vec3::ZERO, Vec3::Z, 45.0, 64, 32)
            .unwrap()
            .at(0.0)
            .unwrap()
    }

    #[test]
    fn target_projects_to_image_centre() {
        let c = camera();
        let (r, depth) = c.raster_from_world(Vec3::ZERO);
        assert!((r - Vec2::new(32.0, 16.0)).length() < 1e-4, "{r}");
        assert!((depth - 26f32.sqrt()).abs() < 1e-5);
    }

    #[test]
    fn raster_world_round_trip() {
        let c = camera();
        let p = Vec3::new(0.7, 0.4, -0.3);
        let (r, depth) = c.raster_from_world(p);
        let q = c.world_from_raster(r, depth);
        assert!((p - q).length() < 1e-4);
        let (o, d) = c.world_ray(r);
        assert!(((p - o).normalize() - d).length() < 1e-5);
    }

    #[test]
    fn vertical_fov_spans_image_height() {
        let c = Camera::new(
            CameraPose::Transform(Transform::IDENTITY.into()),
            90.0,
            200,
            100,
        )
        .unwrap()
        .at(0.0)
        .unwrap();
        // With fov 90°, the point (0, 1, -1) lies on the top edge.
        let (r, _) = c.raster_from_camera(Vec3::new(0.0, 1.0, -1.0));
        assert!((r - Vec2::new(100.0, 0.0)).length() < 1e-4, "{r}");
        // Square pixels: the same offset in x moves as many pixels.
        let (r, _) = c.raster_from_camera(Vec3::new(1.0, 0.0, -1.0));
        assert!((r - Vec2::new(150.0, 50.0)).length() < 1e-4, "{r}");
    }

    #[test]
    fn up_vector_points_up_in_raster() {
        let c = camera();
        let (above, _) = c.raster_from_world(Vec3::new(0.0, 0.0, 0.5));
        assert!(above.y < 16.0);
        let (right, _) = c.raster_from_world(Vec3::new(0.5, 0.0, 0.0));
        assert!(right.x > 32.0);
    }

    #[test]
    fn invalid_parameters_are_errors() {
        let pose = || CameraPose::Transform(Transform::IDENTITY.into());
        assert!(matches!(
            Camera::new(pose(), 0.0, 8, 8),
            Err(CameraError::BadFov(_))
        ));
        assert!(matches!(
            Camera::new(pose(), 45.0, 0, 8),
            Err(CameraError::EmptyImage { .. })
        ));
        assert!(Camera::look_at(Vec3::ZERO, Vec3::ZERO, Vec3::Z, 45.0, 8, 8).is_err());
        assert!(Camera::look_at(Vec3::ZERO, Vec3::Z, Vec3::Z, 45.0, 8, 8).is_err());
        let c = Camera::new(pose(), 45.0, 8, 8).unwrap();
        assert!(c.clone().with_near(-1.0).is_err());
        assert!(c.with_near(0.5).is_ok());
    }

    #[test]
    fn animated_eye_moves() {
        let cam = Camera::new(
            CameraPose::LookAt {
                eye: Animated::from_fn(|t| Vec3::new(0.0, -5.0 + t, 1.0)),
                target: Vec3::new(0.0, 10.0, 0.0).into(),
                up: Vec3::Z,
            },
            45.0,
            16,
            16,
        )
        .unwrap();
        assert!((cam.at(2.0).unwrap().eye() - Vec3::new(0.0, -3.0, 1.0)).length() < 1e-6);
    }
}
