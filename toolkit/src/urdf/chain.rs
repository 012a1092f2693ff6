//! A URDF file as a serial chain at q = 0: its moving joints from the root outwards, in the
//! root link's frame, and the rigid body each one moves (links behind fixed joints merged
//! into it), in that joint's frame.
//!
//! URDF's conventions: a joint's `<origin xyz rpy>` places its frame in the parent link's
//! frame, R = Rz(yaw) Ry(pitch) Rx(roll); its `<axis>` is in that frame (default x); a link's
//! `<inertial>` gives its mass, its centre of mass (`<origin>`) and the inertia tensor about
//! the centre of mass in the frame the origin's rpy rotates to. The same reading as the
//! Python side's `elsync_symbolic.urdf_chain`.

use super::error::UrdfError;
use super::geometry::{
    add, dot, mat_mul, mat_vec, parallel_axis, rpy, scale, sub, transpose, Mat3, Vec3,
};

/// A pose: rotation and position of a frame in the root frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Rotation (rows).
    pub rotation: Mat3,
    /// Position (m).
    pub position: Vec3,
}

impl Pose {
    const IDENTITY: Self = Self {
        rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        position: [0.0; 3],
    };

    fn then(&self, local: &Self) -> Self {
        Self {
            rotation: mat_mul(&self.rotation, &local.rotation),
            position: add(self.position, mat_vec(&self.rotation, local.position)),
        }
    }
}

/// What a moving joint does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// A rotation about the axis (URDF `revolute` or `continuous`).
    Revolute,
    /// A translation along the axis (URDF `prismatic`).
    Prismatic,
}

/// A moving joint at q = 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Its `name`.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Its frame in the root frame.
    pub frame: Pose,
    /// Its unit axis in the root frame.
    pub axis: Vec3,
    /// 1-based line and column of its element.
    pub at: (u32, u32),
}

/// The rigid body one joint moves, in that joint's frame (so a link's numbers are used as
/// written, without a round trip through the root frame).
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Name of the joint's child link.
    pub link: String,
    /// Total mass (kg).
    pub mass: f64,
    /// Centre of mass (m).
    pub com: Vec3,
    /// Inertia about the centre of mass (kg m²).
    pub inertia: Mat3,
    /// Origins of the links fixed to it, beyond its own (a tool frame marks the link's end).
    pub fixed_frames: Vec<Vec3>,
    /// 1-based line and column of its link element.
    pub at: (u32, u32),
}

/// A serial arm.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    /// Moving joints from the root outwards.
    pub joints: Vec<Joint>,
    /// The body each joint moves.
    pub bodies: Vec<Body>,
}

struct Element<'a> {
    name: String,
    node: roxmltree::Node<'a, 'a>,
}

/// Reads the chain of URDF text `text` (named `file` in errors).
///
/// # Errors
/// [`UrdfError`] naming the file, line, column and element: not XML, not a `<robot>`, a
/// joint type other than revolute, continuous, prismatic or fixed, a link parent of two
/// joints or two roots (not a serial chain), a moving joint's child link without
/// `<inertial>` (links fixed to it may have none), a malformed number.
pub fn parse(text: &str, file: &str) -> Result<Chain, UrdfError> {
    let doc = roxmltree::Document::parse(text).map_err(|e| {
        let pos = e.pos();
        UrdfError::new(file, (pos.row, pos.col), "(file)", format!("not XML: {e}"))
    })?;
    let robot = doc.root_element();
    let err = |node: roxmltree::Node, element: String, problem: String| {
        let pos = doc.text_pos_at(node.range().start);
        UrdfError::new(file, (pos.row, pos.col), &element, problem)
    };
    if robot.tag_name().name() != "robot" {
        return Err(err(
            robot,
            "(root)".into(),
            "the root element is not <robot>".into(),
        ));
    }
    let named = |tag: &str| -> Result<Vec<Element>, UrdfError> {
        robot
            .children()
            .filter(|n| n.has_tag_name(tag))
            .map(|node| match node.attribute("name") {
                Some(name) => Ok(Element {
                    name: name.to_string(),
                    node,
                }),
                None => Err(err(node, format!("<{tag}>"), "has no name".into())),
            })
            .collect()
    };
    let (links, joints) = (named("link")?, named("joint")?);
    let context = Context { doc: &doc, file };
    context.walk(&links, &joints)
}

struct Context<'d> {
    doc: &'d roxmltree::Document<'d>,
    file: &'d str,
}

impl Context<'_> {
    fn at(&self, node: roxmltree::Node) -> (u32, u32) {
        let pos = self.doc.text_pos_at(node.range().start);
        (pos.row, pos.col)
    }

    fn error(&self, node: roxmltree::Node, element: &str, problem: impl Into<String>) -> UrdfError {
        UrdfError::new(self.file, self.at(node), element, problem.into())
    }

    fn child_link<'a>(&self, joint: &'a Element, tag: &str) -> Result<&'a str, UrdfError> {
        let what = format!("joint '{}'", joint.name);
        joint
            .node
            .children()
            .find(|n| n.has_tag_name(tag))
            .and_then(|n| n.attribute("link"))
            .ok_or_else(|| self.error(joint.node, &what, format!("no <{tag} link=…>")))
    }

    fn walk(&self, links: &[Element], joints: &[Element]) -> Result<Chain, UrdfError> {
        let mut children: Vec<(&str, &Element)> = Vec::new();
        for joint in joints {
            children.push((self.child_link(joint, "parent")?, joint));
        }
        for (parent, joint) in &children {
            if let Some((_, other)) = children
                .iter()
                .find(|(p, j)| p == parent && j.name != joint.name)
            {
                let link = links
                    .iter()
                    .find(|l| l.name == *parent)
                    .map_or(joint.node, |l| l.node);
                return Err(self.error(
                    link,
                    &format!("link '{parent}'"),
                    format!(
                        "not a serial chain: the link is the parent of joints '{}' and '{}'",
                        joint.name, other.name
                    ),
                ));
            }
        }
        let mut child_of = Vec::new();
        for joint in joints {
            child_of.push(self.child_link(joint, "child")?);
        }
        let roots: Vec<&Element> = links
            .iter()
            .filter(|l| !child_of.contains(&l.name.as_str()))
            .collect();
        let [root] = roots.as_slice() else {
            let names: Vec<&str> = roots.iter().map(|l| l.name.as_str()).collect();
            return Err(UrdfError::new(
                self.file,
                (1, 1),
                "(robot)",
                format!("not a serial chain: {} root links {names:?}", roots.len()),
            ));
        };
        self.bodies_from(root, links, &children)
    }

    fn bodies_from(
        &self,
        root: &Element,
        links: &[Element],
        children: &[(&str, &Element)],
    ) -> Result<Chain, UrdfError> {
        let mut chain = Chain {
            joints: Vec::new(),
            bodies: Vec::new(),
        };
        let mut parts: Vec<Vec<(Pose, &Element)>> = Vec::new();
        let mut pose = Pose::IDENTITY; // the current link's frame in the root frame
        let mut local = Pose::IDENTITY; // the same in the frame of the last moving joint
        let mut link = root.name.as_str();
        while let Some((_, joint)) = children.iter().find(|(p, _)| *p == link) {
            let what = format!("joint '{}'", joint.name);
            let kind = joint.node.attribute("type").unwrap_or("");
            let origin = self.origin(joint.node, &what)?;
            pose = pose.then(&origin);
            let child = self.child_link(joint, "child")?;
            let Some(child_link) = links.iter().find(|l| l.name == child) else {
                return Err(self.error(
                    joint.node,
                    &what,
                    format!("child link '{child}' is missing"),
                ));
            };
            local = local.then(&origin);
            let moving = match kind {
                "revolute" | "continuous" => Some(JointKind::Revolute),
                "prismatic" => Some(JointKind::Prismatic),
                "fixed" => None,
                other => {
                    return Err(self.error(
                        joint.node,
                        &what,
                        format!(
                            "joint type '{other}' is not one the toolkit reads (revolute, \
                             continuous, prismatic, fixed)"
                        ),
                    ))
                }
            };
            if let Some(kind) = moving {
                let axis = self
                    .vector(joint.node, "axis", "xyz", &what)?
                    .unwrap_or([1.0, 0.0, 0.0]);
                let norm = dot(axis, axis).sqrt();
                if !(norm > 0.0 && norm.is_finite()) {
                    return Err(self.error(joint.node, &what, "its axis is zero"));
                }
                chain.joints.push(Joint {
                    name: joint.name.clone(),
                    kind,
                    frame: pose,
                    axis: mat_vec(&pose.rotation, scale(axis, 1.0 / norm)),
                    at: self.at(joint.node),
                });
                parts.push(Vec::new());
                local = Pose::IDENTITY;
            }
            if let Some(body) = parts.last_mut() {
                body.push((local, child_link));
            }
            link = child;
        }
        if chain.joints.is_empty() {
            return Err(UrdfError::new(
                self.file,
                (1, 1),
                "(robot)",
                "no moving joint".into(),
            ));
        }
        for body in parts {
            chain.bodies.push(self.merged(&body)?);
        }
        Ok(chain)
    }

    /// One body from the links rigidly attached to a joint's child (parallel-axis theorem).
    fn merged(&self, parts: &[(Pose, &Element)]) -> Result<Body, UrdfError> {
        let mut masses = Vec::new();
        for (k, (pose, link)) in parts.iter().enumerate() {
            let what = format!("link '{}'", link.name);
            let Some(inertial) = link.node.children().find(|n| n.has_tag_name("inertial")) else {
                if k > 0 {
                    continue; // a frame fixed to the body (a tool, a sensor) may be massless
                }
                return Err(self.error(link.node, &what, "moving link without <inertial>"));
            };
            let mass_node = inertial.children().find(|n| n.has_tag_name("mass"));
            let mass = match mass_node {
                Some(n) => self.number(n, "value", &what)?,
                None => return Err(self.error(inertial, &what, "<inertial> without <mass>")),
            };
            let Some(tensor) = inertial.children().find(|n| n.has_tag_name("inertia")) else {
                return Err(self.error(inertial, &what, "<inertial> without <inertia>"));
            };
            let frame = pose.then(&self.origin(inertial, &what)?);
            let mut local = [[0.0; 3]; 3];
            for (name, (i, j)) in [
                ("ixx", (0, 0)),
                ("ixy", (0, 1)),
                ("ixz", (0, 2)),
                ("iyy", (1, 1)),
                ("iyz", (1, 2)),
                ("izz", (2, 2)),
            ] {
                local[i][j] = self.number(tensor, name, &what)?;
                local[j][i] = local[i][j];
            }
            let world = mat_mul(
                &mat_mul(&frame.rotation, &local),
                &transpose(&frame.rotation),
            );
            masses.push((mass, frame.position, world));
        }
        let mass: f64 = masses.iter().map(|m| m.0).sum();
        let com = if mass > 0.0 {
            masses
                .iter()
                .fold([0.0; 3], |acc, (m, c, _)| add(acc, scale(*c, m / mass)))
        } else {
            masses[0].1
        };
        let mut inertia = [[0.0; 3]; 3];
        for (m, c, i) in &masses {
            let shift = parallel_axis(sub(*c, com), *m);
            for r in 0..3 {
                for k in 0..3 {
                    inertia[r][k] += i[r][k] + shift[r][k];
                }
            }
        }
        Ok(Body {
            link: parts[0].1.name.clone(),
            mass,
            com,
            inertia,
            fixed_frames: parts[1..].iter().map(|(pose, _)| pose.position).collect(),
            at: self.at(parts[0].1.node),
        })
    }

    fn origin(&self, node: roxmltree::Node, what: &str) -> Result<Pose, UrdfError> {
        let xyz = self
            .vector(node, "origin", "xyz", what)?
            .unwrap_or([0.0; 3]);
        let angles = self
            .vector(node, "origin", "rpy", what)?
            .unwrap_or([0.0; 3]);
        Ok(Pose {
            rotation: rpy(angles),
            position: xyz,
        })
    }

    /// The three numbers of attribute `attr` of child `<tag>` of `node`, if present.
    fn vector(
        &self,
        node: roxmltree::Node,
        tag: &str,
        attr: &str,
        what: &str,
    ) -> Result<Option<Vec3>, UrdfError> {
        let Some(child) = node.children().find(|n| n.has_tag_name(tag)) else {
            return Ok(None);
        };
        let Some(text) = child.attribute(attr) else {
            return Ok(None);
        };
        let numbers: Result<Vec<f64>, _> = text.split_whitespace().map(str::parse::<f64>).collect();
        match numbers.as_deref() {
            Ok([x, y, z]) if [x, y, z].iter().all(|v| v.is_finite()) => Ok(Some([*x, *y, *z])),
            _ => Err(self.error(
                child,
                what,
                format!("<{tag} {attr}=\"{text}\"> is not three finite numbers"),
            )),
        }
    }

    fn number(&self, node: roxmltree::Node, attr: &str, what: &str) -> Result<f64, UrdfError> {
        let tag = node.tag_name().name();
        match node.attribute(attr).map(str::parse::<f64>) {
            Some(Ok(v)) if v.is_finite() => Ok(v),
            Some(_) => {
                Err(self.error(node, what, format!("<{tag} {attr}> is not a finite number")))
            }
            None => Err(self.error(node, what, format!("<{tag}> has no {attr}"))),
        }
    }
}
