//! The JSON form of a pose (used for body poses and contact frames in model files):
//! `{"origin": [x, y, z], "rotation": [rx, ry, rz]}` with a rotation vector (axis × angle, rad),
//! or `{"origin": [..], "z_axis": [..], "x_axis": [..]}` giving the frame's axes in the parent
//! frame (`x_axis` optional: any unit vector normal to `z_axis` is then chosen). Serializes as
//! origin + rotation vector.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FrameSpec {
    #[serde(default)]
    origin: [f64; 3],
    #[serde(default, skip_serializing_if = "Option::is_none")]
    rotation: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    z_axis: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    x_axis: Option<[f64; 3]>,
}

/// The frame with z-axis `z` (and x-axis the part of `x` normal to z, if given).
pub fn frame_from_axes(
    origin: Vector3<f64>,
    z: Vector3<f64>,
    x: Option<Vector3<f64>>,
) -> Option<Isometry3<f64>> {
    let z = z.try_normalize(1e-12)?;
    let seed = x.unwrap_or_else(|| {
        if z.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        }
    });
    let x = (seed - z * z.dot(&seed)).try_normalize(1e-12)?;
    let y = z.cross(&x);
    let rot = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z]));
    Some(Isometry3::from_parts(
        Translation3::from(origin),
        UnitQuaternion::from_rotation_matrix(&rot),
    ))
}

/// `#[serde(with = "frame::serde_frame")]` for `Isometry3<f64>` fields.
pub mod serde_frame {
    use super::*;

    /// Serializes as origin + rotation vector.
    pub fn serialize<S: Serializer>(g: &Isometry3<f64>, s: S) -> Result<S::Ok, S::Error> {
        let o = g.translation.vector;
        let r = g.rotation.scaled_axis();
        FrameSpec {
            origin: [o.x, o.y, o.z],
            rotation: Some([r.x, r.y, r.z]),
            z_axis: None,
            x_axis: None,
        }
        .serialize(s)
    }

    /// Deserializes either form.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Isometry3<f64>, D::Error> {
        use serde::de::Error;
        let f = FrameSpec::deserialize(d)?;
        let origin = Vector3::from(f.origin);
        if !origin.iter().all(|v| v.is_finite()) {
            return Err(D::Error::custom("frame origin is not finite"));
        }
        match (f.rotation, f.z_axis) {
            (Some(_), Some(_)) => Err(D::Error::custom(
                "a frame takes either \"rotation\" or \"z_axis\", not both",
            )),
            (_, Some(z)) => frame_from_axes(origin, Vector3::from(z), f.x_axis.map(Vector3::from))
                .ok_or_else(|| D::Error::custom("frame z_axis is zero or parallel to x_axis")),
            (r, None) => {
                let r = Vector3::from(r.unwrap_or([0.0; 3]));
                Ok(Isometry3::from_parts(
                    Translation3::from(origin),
                    UnitQuaternion::from_scaled_axis(r),
                ))
            }
        }
    }
}
