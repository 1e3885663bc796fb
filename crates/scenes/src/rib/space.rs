//! RIB matrices as the engine's transforms, and RIB's left-handed camera as the engine's
//! right-handed one.
//!
//! The engine moves objects by similarities (rotation, uniform scale, translation). A RIB
//! matrix is one when its 3×3 part is a positive multiple of a rotation (within
//! [`SIMILARITY_TOLERANCE`]) and it has no perspective row; [`similarity`] decomposes it.
//! Other object transforms (non-uniform scale, shear, mirroring) are the caller's to bake
//! into point geometry or refuse.
//!
//! Camera: RIB camera space has +z into the screen (left-handed), the engine's −z. With
//! `F = diag(1, 1, −1)`, `K = F · camera_from_world` is the engine's camera when it is a proper
//! similarity — a RIB written from a right-handed scene starts its camera with `Scale 1 1 -1`,
//! as exporters do (ours too). Otherwise (a RIB authored left-handed) `R_y(180°)·camera_from_world`
//! is proper and sees the world mirrored left to right, so the image is flipped back
//! ([`CameraSpace::mirrored`]).

use glam::{Mat3, Mat4, Quat, Vec3, Vec4};
use render::transform::Transform;

/// Largest relative deviation from orthogonality accepted as a similarity.
pub const SIMILARITY_TOLERANCE: f32 = 1e-4;

/// `m` as a similarity, or `None` when it is not one.
pub fn similarity(m: &Mat4) -> Option<Transform> {
    if !m.is_finite() || m.row(3) != Vec4::new(0.0, 0.0, 0.0, 1.0) {
        return None;
    }
    let l = Mat3::from_mat4(*m);
    let det = l.determinant();
    if det <= 0.0 {
        return None;
    }
    let s = det.cbrt();
    let r = l * (1.0 / s);
    let gram = r.transpose() * r;
    let off = (gram - Mat3::IDENTITY).to_cols_array();
    if off.iter().any(|x| x.abs() > SIMILARITY_TOLERANCE) {
        return None;
    }
    let rotation = Quat::from_mat3(&r).normalize();
    Some(Transform::new(rotation, s, m.w_axis.truncate()))
}

/// The engine's camera pose for a RIB `camera_from_world`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraSpace {
    /// `world_from_camera` (engine camera space: −z forward, y up).
    pub world_from_camera: Transform,
    /// Whether the rendered image must be flipped left to right.
    pub mirrored: bool,
}

/// The camera of a RIB `camera_from_world`, or `None` when neither reading is a similarity.
pub fn camera_space(camera_from_world: &Mat4) -> Option<CameraSpace> {
    let flip = Mat4::from_scale(Vec3::new(1.0, 1.0, -1.0));
    let k = flip * *camera_from_world;
    if let Some(t) = similarity(&k) {
        return Some(CameraSpace {
            world_from_camera: t.inverse(),
            mirrored: false,
        });
    }
    let k = Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)) * k;
    similarity(&k).map(|t| CameraSpace {
        world_from_camera: t.inverse(),
        mirrored: true,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn similarities_decompose_and_others_do_not() {
        let t = Transform::new(Quat::from_rotation_y(0.7), 2.5, Vec3::new(1.0, -2.0, 3.0));
        let back = similarity(&t.to_mat4()).unwrap();
        let p = Vec3::new(0.3, 0.4, -0.5);
        assert!((back.transform_point(p) - t.transform_point(p)).length() < 1e-5);
        assert!(similarity(&Mat4::from_scale(Vec3::new(1.0, 2.0, 1.0))).is_none());
        assert!(similarity(&Mat4::from_scale(Vec3::new(1.0, 1.0, -1.0))).is_none());
    }

    #[test]
    fn a_left_handed_camera_is_mirrored_and_a_flipped_one_is_not() {
        // RIB: the camera 5 units in front of the origin, looking down +z at it.
        let rib = Mat4::from_translation(Vec3::new(0.0, 0.0, 5.0));
        let c = camera_space(&rib).unwrap();
        assert!(c.mirrored);
        // The world origin is 5 units in front (engine −z) of the eye.
        let eye = c.world_from_camera.transform_point(Vec3::ZERO);
        let ahead = c.world_from_camera.transform_vector(-Vec3::Z);
        assert!((eye + ahead * 5.0).length() < 1e-5, "{eye} {ahead}");
        let flipped = Mat4::from_scale(Vec3::new(1.0, 1.0, -1.0)) * rib;
        assert!(!camera_space(&flipped).unwrap().mirrored);
    }
}
