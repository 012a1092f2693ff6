//! Is a URDF chain the paper's arm? Two revolute joints whose axes are parallel (same sense)
//! and horizontal (gravity along −z of the root frame), link 1 horizontal at q = 0 with
//! positive q1 raising it, both centres of mass on the line of the arm at q = 0 (so M and G
//! are those of (equ01), no phase offset): then the paper's physical parameters are
//! l1 = the distance between the axes, lc1, lc2 = the centres of mass along the arm,
//! J1, J2 = a·I·a about the centres of mass, l2 = the distance from joint 2 to the frame of a
//! link fixed to link 2 (its tool or tip). Anything else is refused, naming what differs.

use super::chain::{Body, Chain, Joint, JointKind};
use super::error::UrdfError;
use super::geometry::{cross, dot, mat_vec, norm, scale, sub, transpose, Vec3};
use crate::model::RobotParams;

/// Geometric tolerance, relative to the arm's size (the largest of its lengths): URDF numbers
/// are decimals whose composition rounds at ~1e-16; 1e-9 of the size is far above rounding and
/// far below any offset that changes the dynamics visibly.
pub const TOLERANCE: f64 = 1e-9;

const UP: Vec3 = [0.0, 0.0, 1.0];

/// The paper's parameters of `chain` with gravity `g` (file `file` for messages).
///
/// # Errors
/// [`UrdfError`] at the joint or link that differs from the paper's arm (module doc).
pub fn paper_params(chain: &Chain, g: f64, file: &str) -> Result<RobotParams, UrdfError> {
    let refuse = |at: (u32, u32), element: String, problem: String| {
        UrdfError::new(file, at, &element, problem)
    };
    let names: Vec<&str> = chain.joints.iter().map(|j| j.name.as_str()).collect();
    let [shoulder, elbow] = chain.joints.as_slice() else {
        return Err(refuse(
            chain.joints[0].at,
            "(robot)".into(),
            format!(
                "the paper's arm has two revolute joints, this one has {} moving joints {names:?}",
                names.len()
            ),
        ));
    };
    for joint in [shoulder, elbow] {
        if joint.kind != JointKind::Revolute {
            return Err(refuse(
                joint.at,
                format!("joint '{}'", joint.name),
                "is prismatic; the paper's arm has two revolute joints".into(),
            ));
        }
    }
    let axis = shoulder.axis;
    let link1 = sub(elbow.frame.position, shoulder.frame.position);
    let along = |v: Vec3| sub(v, scale(axis, dot(v, axis)));
    let l1 = norm(along(link1));
    let size = [l1, norm(link1)].into_iter().fold(0.0, f64::max);
    let tol = TOLERANCE * size.max(f64::MIN_POSITIVE);
    let joint_el = |name: &str| format!("joint '{name}'");
    if dot(elbow.axis, axis) < 1.0 - TOLERANCE {
        return Err(refuse(
            elbow.at,
            joint_el(&elbow.name),
            format!(
                "axis is not parallel to joint '{}' in the same sense (cos of the angle {})",
                shoulder.name,
                dot(elbow.axis, axis)
            ),
        ));
    }
    if dot(axis, UP).abs() > TOLERANCE {
        return Err(refuse(
            shoulder.at,
            joint_el(&shoulder.name),
            format!(
                "axis is not horizontal (gravity is along −z of the root frame; axis·z = {})",
                dot(axis, UP)
            ),
        ));
    }
    if l1 <= 0.0 {
        return Err(refuse(
            elbow.at,
            joint_el(&elbow.name),
            format!("lies on the axis of joint '{}' (l1 = 0)", shoulder.name),
        ));
    }
    let d = scale(along(link1), 1.0 / l1);
    if dot(d, UP).abs() > TOLERANCE {
        return Err(refuse(elbow.at, joint_el(&elbow.name), format!("link 1 is not horizontal at q = 0 (the paper measures q1 from the horizontal): its direction has z = {}", dot(d, UP))));
    }
    if dot(cross(axis, d), UP) < 0.0 {
        return Err(refuse(
            shoulder.at,
            joint_el(&shoulder.name),
            "positive q1 lowers link 1 (the paper's q1 raises it): reverse both axes".into(),
        ));
    }
    let on_line = |body: &Body, joint: &Joint| -> Result<f64, UrdfError> {
        let r = along(mat_vec(&joint.frame.rotation, body.com));
        let lc = dot(r, d);
        let off = norm(sub(r, scale(d, lc)));
        if off > tol {
            return Err(refuse(body.at, format!("link '{}'", body.link), format!("centre of mass is {off} m off the line of the arm at q = 0 (the paper's M has no phase offset)")));
        }
        Ok(lc)
    };
    let [body1, body2] = chain.bodies.as_slice() else {
        unreachable!("one body per moving joint")
    };
    let lc1 = on_line(body1, shoulder)?;
    let lc2 = on_line(body2, elbow)?;
    let Some(tip) = body2.fixed_frames.last() else {
        return Err(refuse(
            body2.at,
            format!("link '{}'", body2.link),
            "has no link fixed to it to mark its end (l2: add a tool link by a fixed joint)".into(),
        ));
    };
    // the joint's own axis in its frame (the inertia is in that frame)
    let inertia = |b: &Body, j: &Joint| {
        let local = mat_vec(&transpose(&j.frame.rotation), j.axis);
        dot(local, mat_vec(&b.inertia, local))
    };
    Ok(RobotParams {
        m1: body1.mass,
        m2: body2.mass,
        l1,
        l2: norm(along(mat_vec(&elbow.frame.rotation, *tip))),
        lc1,
        lc2,
        j1: inertia(body1, shoulder),
        j2: inertia(body2, elbow),
        g,
    })
}
