//! URDF.
//!
//! The serial chain from the root link to a tip link (given in [`LoadOptions::tip`], or the
//! single leaf link) is read from the `<joint>` elements: `revolute`, `continuous` (revolute
//! without position limits), `prismatic` and `fixed`. Each joint contributes its `<origin>` as a
//! constant step, then (if movable) its motion about or along `<axis>`. `<limit>` gives the
//! position limits (revolute and prismatic joints) and the velocity limit; the `<inertial>`
//! elements of the links on the chain are kept for simulation. A movable joint on the chain with
//! a `<mimic>` element (its variable coupled to another joint's) is refused with its line: the
//! engine has no coupled joints, and treating it as independent would plan motions the robot
//! cannot make. Joints and links off the chain are checked but otherwise ignored (a mimic
//! gripper finger off the chain is fine), as are elements the engine does not use (`<visual>`,
//! `<collision>`, `<transmission>`, `<gazebo>`, ...).

use std::collections::{HashMap, HashSet};
use std::path::Path;

use roxmltree::{Document, Node};

use super::dh::push_fixed;
use super::error::line_of;
use super::{
    ChainStep, DescriptionError, ErrorKind, Inertial, Joint, JointKind, JointLimits, LoadOptions,
    RobotDescription, TaskKind, Transform,
};

/// Builds errors for one file.
struct Ctx<'a> {
    text: &'a str,
    path: &'a Path,
}

impl Ctx<'_> {
    fn err(&self, pos: Option<usize>, kind: ErrorKind, message: String) -> DescriptionError {
        DescriptionError::new(self.path, pos.map(|p| line_of(self.text, p)), kind, message)
    }

    fn at(&self, node: Node, kind: ErrorKind, message: String) -> DescriptionError {
        self.err(Some(node.range().start), kind, message)
    }

    /// A required attribute.
    fn required<'a>(
        &self,
        node: Node<'a, '_>,
        attr: &str,
        owner: &str,
    ) -> Result<&'a str, DescriptionError> {
        node.attribute(attr).ok_or_else(|| {
            self.at(
                node,
                ErrorKind::Missing,
                format!(
                    "<{}> {owner}has no `{attr}` attribute",
                    node.tag_name().name()
                ),
            )
        })
    }

    /// An attribute of `N` whitespace-separated finite numbers, or `None` if absent.
    fn numbers<const N: usize>(
        &self,
        node: Node,
        attr: &str,
        owner: &str,
    ) -> Result<Option<[f64; N]>, DescriptionError> {
        let Some(a) = node.attribute_node(attr) else {
            return Ok(None);
        };
        let value = a.value();
        let err = |what: String| {
            self.err(
                Some(a.range_value().start),
                ErrorKind::Value,
                format!(
                    "attribute {attr}=\"{value}\" of <{}> {owner}{what}",
                    node.tag_name().name()
                ),
            )
        };
        let parts: Vec<&str> = value.split_whitespace().collect();
        if parts.len() != N {
            let s = if N == 1 { "" } else { "s" };
            return Err(err(format!(
                "must hold {N} number{s}, found {}",
                parts.len()
            )));
        }
        let mut out = [0.0; N];
        for (o, p) in out.iter_mut().zip(&parts) {
            match p.parse::<f64>() {
                Ok(v) if v.is_finite() => *o = v,
                Ok(_) => return Err(err(format!(": \"{p}\" is not a finite number"))),
                Err(_) => return Err(err(format!(": \"{p}\" is not a number"))),
            }
        }
        Ok(Some(out))
    }

    fn number(&self, node: Node, attr: &str, owner: &str) -> Result<Option<f64>, DescriptionError> {
        Ok(self.numbers::<1>(node, attr, owner)?.map(|[v]| v))
    }

    /// The `<origin>` child of `node` (identity if absent).
    fn origin(&self, node: Node, owner: &str) -> Result<Transform, DescriptionError> {
        let Some(origin) = child(node, "origin") else {
            return Ok(Transform::IDENTITY);
        };
        let xyz = self.numbers::<3>(origin, "xyz", owner)?.unwrap_or([0.0; 3]);
        let rpy = self.numbers::<3>(origin, "rpy", owner)?.unwrap_or([0.0; 3]);
        Ok(Transform::from_xyz_rpy(xyz, rpy))
    }
}

/// The first child element of `node` named `name`.
fn child<'a, 'i>(node: Node<'a, 'i>, name: &str) -> Option<Node<'a, 'i>> {
    node.children()
        .find(|c| c.is_element() && c.tag_name().name() == name)
}

/// The motion of a URDF joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum UrdfKind {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
}

/// One parsed `<joint>`.
struct RawJoint<'a, 'i> {
    node: Node<'a, 'i>,
    name: &'a str,
    kind: UrdfKind,
    parent: &'a str,
    child: &'a str,
    origin: Transform,
    axis: [f64; 3],
    limits: JointLimits,
    /// The `<mimic>` element: this joint follows another joint's variable.
    mimic: Option<Node<'a, 'i>>,
}

fn parse_joint<'a, 'i>(
    ctx: &Ctx,
    node: Node<'a, 'i>,
) -> Result<RawJoint<'a, 'i>, DescriptionError> {
    let name = ctx.required(node, "name", "")?;
    let owner = format!("in joint \"{name}\" ");
    let type_attr = ctx.required(node, "type", &owner)?;
    let kind = match type_attr {
        "revolute" => UrdfKind::Revolute,
        "continuous" => UrdfKind::Continuous,
        "prismatic" => UrdfKind::Prismatic,
        "fixed" => UrdfKind::Fixed,
        other => {
            let pos = node
                .attribute_node("type")
                .map_or(node.range().start, |a| a.range_value().start);
            return Err(ctx.err(
                Some(pos),
                ErrorKind::JointType,
                format!(
                    "joint \"{name}\": unsupported joint type \"{other}\" (expected \"revolute\", \
                     \"continuous\", \"prismatic\" or \"fixed\")"
                ),
            ));
        }
    };
    let link_of = |tag: &str| -> Result<&'a str, DescriptionError> {
        let element = child(node, tag).ok_or_else(|| {
            ctx.at(
                node,
                ErrorKind::Missing,
                format!("joint \"{name}\" has no <{tag}> element"),
            )
        })?;
        ctx.required(element, "link", &owner)
    };
    let parent = link_of("parent")?;
    let child_link = link_of("child")?;
    let origin = ctx.origin(node, &owner)?;

    let movable = kind != UrdfKind::Fixed;
    let mut axis = [1.0, 0.0, 0.0];
    if let Some(axis_node) = child(node, "axis")
        && let Some(a) = ctx.numbers::<3>(axis_node, "xyz", &owner)?
    {
        let norm = a.iter().map(|c| c * c).sum::<f64>().sqrt();
        if norm > 1e-12 {
            axis = a.map(|c| c / norm);
        } else if movable {
            return Err(ctx.at(
                axis_node,
                ErrorKind::Value,
                format!("joint \"{name}\": the axis is the zero vector"),
            ));
        }
    }

    let mut limits = JointLimits::default();
    if let Some(limit) = child(node, "limit") {
        let lower = ctx.number(limit, "lower", &owner)?;
        let upper = ctx.number(limit, "upper", &owner)?;
        let velocity = ctx.number(limit, "velocity", &owner)?;
        ctx.number(limit, "effort", &owner)?;
        if matches!(kind, UrdfKind::Revolute | UrdfKind::Prismatic)
            && (lower.is_some() || upper.is_some())
        {
            // URDF: a missing bound is 0.
            let (lo, hi) = (lower.unwrap_or(0.0), upper.unwrap_or(0.0));
            if lo > hi {
                return Err(ctx.at(
                    limit,
                    ErrorKind::Value,
                    format!(
                        "joint \"{name}\": the position limits are reversed (lower {lo} > upper {hi})"
                    ),
                ));
            }
            limits.position = Some([lo, hi]);
        }
        match velocity {
            Some(v) if v < 0.0 => {
                return Err(ctx.at(
                    limit,
                    ErrorKind::Value,
                    format!("joint \"{name}\": the velocity limit must not be negative, got {v}"),
                ));
            }
            Some(v) if v > 0.0 => limits.velocity = Some(v),
            _ => {}
        }
    }

    Ok(RawJoint {
        node,
        name,
        kind,
        parent,
        child: child_link,
        origin,
        axis,
        limits,
        mimic: child(node, "mimic"),
    })
}

/// The `<inertial>` of `link`, carried by actuated joint `body` at `link_frame` (the link frame
/// in the body frame).
fn parse_inertial(
    ctx: &Ctx,
    link: &str,
    node: Node,
    body: Option<usize>,
    link_frame: &Transform,
) -> Result<Inertial, DescriptionError> {
    let owner = format!("in link \"{link}\" ");
    let origin = ctx.origin(node, &owner)?;
    let mass_node = child(node, "mass").ok_or_else(|| {
        ctx.at(
            node,
            ErrorKind::Missing,
            format!("the <inertial> of link \"{link}\" has no <mass>"),
        )
    })?;
    let mass = ctx.number(mass_node, "value", &owner)?.ok_or_else(|| {
        ctx.at(
            mass_node,
            ErrorKind::Missing,
            format!("<mass> {owner}has no `value` attribute"),
        )
    })?;
    if mass < 0.0 {
        return Err(ctx.at(
            mass_node,
            ErrorKind::Value,
            format!("link \"{link}\": the mass must not be negative"),
        ));
    }
    let mut inertia = [0.0; 6];
    if let Some(i) = child(node, "inertia") {
        for (slot, key) in inertia
            .iter_mut()
            .zip(["ixx", "ixy", "ixz", "iyy", "iyz", "izz"])
        {
            *slot = ctx.number(i, key, &owner)?.unwrap_or(0.0);
        }
    }
    Ok(Inertial {
        link: link.to_string(),
        origin,
        mass,
        inertia,
        body,
        placement: link_frame.then(&origin),
        key: format!(
            "link \"{link}\" <inertial> (line {})",
            line_of(ctx.text, node.range().start)
        ),
    })
}

/// Parse a URDF robot file; `path` names the file in errors and is kept as the source.
pub fn parse(
    text: &str,
    path: &Path,
    options: &LoadOptions,
) -> Result<RobotDescription, DescriptionError> {
    let ctx = Ctx { text, path };
    let doc = Document::parse(text).map_err(|e| {
        DescriptionError::new(
            path,
            Some(e.pos().row as usize),
            ErrorKind::Syntax,
            format!("malformed XML: {e}"),
        )
    })?;
    let robot = doc.root_element();
    if robot.tag_name().name() != "robot" {
        return Err(ctx.at(
            robot,
            ErrorKind::Format,
            format!(
                "the root element is <{}>, expected <robot>",
                robot.tag_name().name()
            ),
        ));
    }
    let name = match robot.attribute("name") {
        Some(n) => n.to_string(),
        None => path
            .file_stem()
            .map_or_else(|| "robot".to_string(), |s| s.to_string_lossy().into_owned()),
    };

    // Links, in document order.
    let mut links: Vec<(&str, Node)> = Vec::new();
    let mut link_index: HashMap<&str, usize> = HashMap::new();
    for node in robot
        .children()
        .filter(|c| c.is_element() && c.tag_name().name() == "link")
    {
        let link = ctx.required(node, "name", "")?;
        if link_index.insert(link, links.len()).is_some() {
            return Err(ctx.at(
                node,
                ErrorKind::Structure,
                format!("link \"{link}\" is declared twice"),
            ));
        }
        links.push((link, node));
    }
    if links.is_empty() {
        return Err(ctx.at(
            robot,
            ErrorKind::Missing,
            "the robot has no <link> elements".to_string(),
        ));
    }

    // Joints, with the tree structure.
    let mut joints: Vec<RawJoint> = Vec::new();
    let mut joint_names: HashSet<&str> = HashSet::new();
    let mut parent_joint: HashMap<&str, usize> = HashMap::new();
    let mut children: HashMap<&str, Vec<usize>> = HashMap::new();
    for node in robot
        .children()
        .filter(|c| c.is_element() && c.tag_name().name() == "joint")
    {
        let j = parse_joint(&ctx, node)?;
        if !joint_names.insert(j.name) {
            return Err(ctx.at(
                node,
                ErrorKind::Structure,
                format!("joint \"{}\" is declared twice", j.name),
            ));
        }
        for (role, link) in [("parent", j.parent), ("child", j.child)] {
            if !link_index.contains_key(link) {
                return Err(ctx.at(
                    node,
                    ErrorKind::Structure,
                    format!(
                        "joint \"{}\": the {role} link \"{link}\" is not declared",
                        j.name
                    ),
                ));
            }
        }
        if let Some(&first) = parent_joint.get(j.child) {
            return Err(ctx.at(
                node,
                ErrorKind::Structure,
                format!(
                    "link \"{}\" is the child of two joints, \"{}\" and \"{}\"",
                    j.child, joints[first].name, j.name
                ),
            ));
        }
        parent_joint.insert(j.child, joints.len());
        children.entry(j.parent).or_default().push(joints.len());
        joints.push(j);
    }

    // The root: exactly one link that is no joint's child.
    let roots: Vec<&(&str, Node)> = links
        .iter()
        .filter(|(l, _)| !parent_joint.contains_key(l))
        .collect();
    let root = match roots.as_slice() {
        [] => {
            return Err(ctx.err(
                None,
                ErrorKind::Structure,
                "the links form a cycle: every link is the child of a joint, so there is no root link".to_string(),
            ));
        }
        [(root, _)] => *root,
        [(first, _), (second, node), ..] => {
            return Err(ctx.at(
                *node,
                ErrorKind::Structure,
                format!(
                    "link \"{second}\" is a second root (no joint has it as child; the first root is \
                     \"{first}\"): the links must form one tree"
                ),
            ));
        }
    };

    // Every link must be reachable from the root; the rest lie on cycles.
    let mut reached: HashSet<&str> = HashSet::from([root]);
    let mut stack = vec![root];
    while let Some(link) = stack.pop() {
        for &j in children.get(link).map_or(&[][..], Vec::as_slice) {
            if reached.insert(joints[j].child) {
                stack.push(joints[j].child);
            }
        }
    }
    if reached.len() != links.len() {
        let lost: Vec<String> = links
            .iter()
            .filter(|(l, _)| !reached.contains(l))
            .map(|(l, _)| format!("\"{l}\""))
            .collect();
        let node = links
            .iter()
            .find(|(l, _)| !reached.contains(l))
            .map(|(_, n)| *n);
        return Err(ctx.err(
            node.map(|n| n.range().start),
            ErrorKind::Structure,
            format!(
                "the links form a cycle: {} cannot be reached from the root link \"{root}\"",
                lost.join(", ")
            ),
        ));
    }

    // The tip.
    let tip: &str = match &options.tip {
        Some(tip) => {
            if !link_index.contains_key(tip.as_str()) {
                let leaves: Vec<String> = leaves(&links, &children);
                return Err(ctx.err(
                    None,
                    ErrorKind::TipNotFound,
                    format!(
                        "the tip link \"{tip}\" is not a link of the robot (leaf links: {})",
                        leaves.join(", ")
                    ),
                ));
            }
            tip.as_str()
        }
        None => {
            let leaf_links: Vec<&str> = links
                .iter()
                .map(|(l, _)| *l)
                .filter(|l| !children.contains_key(l))
                .collect();
            match leaf_links.as_slice() {
                [leaf] => leaf,
                _ => {
                    return Err(ctx.err(
                        None,
                        ErrorKind::Structure,
                        format!(
                            "the robot has several leaf links ({}): pass the tip link to use \
                             (`--tip LINK`, or `tip` in the job)",
                            leaves(&links, &children).join(", ")
                        ),
                    ));
                }
            }
        }
    };

    // The path root → tip, walking up from the tip (bounded: the tree has no cycles).
    let mut path_joints: Vec<usize> = Vec::new();
    let mut link = tip;
    while let Some(&j) = parent_joint.get(link) {
        if path_joints.len() > joints.len() {
            return Err(ctx.err(
                None,
                ErrorKind::Structure,
                "the links form a cycle".to_string(),
            ));
        }
        path_joints.push(j);
        link = joints[j].parent;
    }
    path_joints.reverse();

    let mut out_joints = Vec::new();
    let mut chain = Vec::new();
    let mut inertials = Vec::new();
    let mut body_links = Vec::new();
    // The actuated joint carrying the links reached so far, and their link frame in its frame.
    let mut body: Option<usize> = None;
    let mut link_frame = Transform::IDENTITY;
    let mut push_inertial =
        |link: &str, body: Option<usize>, frame: &Transform| -> Result<(), DescriptionError> {
            if let Some(&i) = link_index.get(link)
                && let Some(node) = child(links[i].1, "inertial")
            {
                inertials.push(parse_inertial(&ctx, link, node, body, frame)?);
            }
            Ok(())
        };
    push_inertial(root, body, &link_frame)?;
    for &j in &path_joints {
        let joint = &joints[j];
        push_fixed(&mut chain, joint.origin);
        link_frame = link_frame.then(&joint.origin);
        let kind = match joint.kind {
            UrdfKind::Revolute | UrdfKind::Continuous => Some(JointKind::Revolute),
            UrdfKind::Prismatic => Some(JointKind::Prismatic),
            UrdfKind::Fixed => None,
        };
        if let (Some(_), Some(mimic)) = (kind, joint.mimic) {
            let leader = mimic.attribute("joint").unwrap_or("?");
            return Err(ctx.at(
                mimic,
                ErrorKind::Unsupported,
                format!(
                    "joint \"{}\" on the chain to \"{tip}\" follows joint \"{leader}\" (<mimic>): \
                     coupled joints are not supported, and planning it as an independent joint \
                     would break the coupling; make it fixed, remove the <mimic>, or end the \
                     chain before it (--tip)",
                    joint.name
                ),
            ));
        }
        if let Some(kind) = kind {
            chain.push(ChainStep::Joint {
                index: out_joints.len(),
                axis: joint.axis,
                offset: 0.0,
            });
            // The child link frame is the frame right after the motion step.
            body = Some(out_joints.len());
            link_frame = Transform::IDENTITY;
            body_links.push(joint.child.to_string());
            out_joints.push(Joint {
                name: joint.name.to_string(),
                kind,
                limits: joint.limits,
            });
        }
        push_inertial(joint.child, body, &link_frame)?;
    }
    if out_joints.is_empty() {
        let line = path_joints.last().map(|&j| joints[j].node.range().start);
        return Err(ctx.err(
            line,
            ErrorKind::Structure,
            format!("the chain from \"{root}\" to \"{tip}\" has no movable joints"),
        ));
    }

    let task = options.task.unwrap_or(if out_joints.len() >= 6 {
        TaskKind::Pose
    } else {
        TaskKind::Position
    });
    Ok(RobotDescription {
        name,
        source: path.to_path_buf(),
        joints: out_joints,
        chain,
        task,
        cartesian_limits: None,
        default_job: None,
        home: None,
        inertials,
        links: body_links,
        drives: Vec::new(),
        gravity: None,
    })
}

/// The names of the leaf links (no joint has them as parent), quoted, in document order.
fn leaves(links: &[(&str, Node)], children: &HashMap<&str, Vec<usize>>) -> Vec<String> {
    links
        .iter()
        .filter(|(l, _)| !children.contains_key(l))
        .map(|(l, _)| format!("\"{l}\""))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::super::dh::tests::{assert_close, axis_angle, eval_chain};
    use super::*;

    const FILE: &str = "robot.urdf";

    fn load(text: &str, tip: Option<&str>) -> Result<RobotDescription, DescriptionError> {
        let options = LoadOptions {
            tip: tip.map(str::to_string),
            task: None,
        };
        parse(text, Path::new(FILE), &options)
    }

    fn ok(text: &str, tip: Option<&str>) -> RobotDescription {
        match load(text, tip) {
            Ok(d) => d,
            Err(e) => panic!("unexpected error: {e}"),
        }
    }

    fn check_err(
        text: &str,
        tip: Option<&str>,
        kind: ErrorKind,
        line: Option<usize>,
        needle: &str,
    ) {
        let e = match load(text, tip) {
            Ok(d) => panic!("expected an error, got {d:?}"),
            Err(e) => e,
        };
        assert_eq!(e.kind, kind, "{e}");
        assert_eq!(e.line, line, "{e}");
        assert!(
            e.message.contains(needle),
            "message {:?} lacks {needle:?}",
            e.message
        );
        assert_eq!(e.file, Path::new(FILE));
    }

    /// A robot from link names and joint elements.
    fn robot(links: &[&str], joints: &str) -> String {
        let mut s = String::from("<?xml version=\"1.0\"?>\n<robot name=\"test\">\n");
        for l in links {
            s.push_str(&format!("  <link name=\"{l}\"/>\n"));
        }
        s.push_str(joints);
        s.push_str("</robot>\n");
        s
    }

    fn joint(name: &str, kind: &str, parent: &str, child: &str, extra: &str) -> String {
        format!(
            "  <joint name=\"{name}\" type=\"{kind}\">\n    <parent link=\"{parent}\"/>\n    <child \
             link=\"{child}\"/>\n{extra}  </joint>\n"
        )
    }

    const ARM: &str = r#"<?xml version="1.0"?>
<robot name="arm">
  <link name="world"/>
  <link name="base">
    <inertial>
      <origin xyz="0 0 0.05"/>
      <mass value="2.5"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.3"/>
    </inertial>
    <visual><geometry><box size="1 1 1"/></geometry></visual>
  </link>
  <link name="upper"/>
  <link name="fore"/>
  <link name="tool0">
    <inertial><mass value="0.5"/><inertia ixx="1" ixy="2" ixz="3" iyy="4" iyz="5" izz="6"/></inertial>
  </link>
  <joint name="mount" type="fixed">
    <parent link="world"/><child link="base"/>
    <origin xyz="0 0 0.1" rpy="0 0 1.5707963267948966"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.3" rpy="0.1 0.2 0.3"/>
    <axis xyz="0 0 2"/>
    <limit lower="-2" upper="2.5" velocity="1.5" effort="10"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="upper"/><child link="fore"/>
    <origin xyz="0.4 0 0"/>
    <limit lower="-1" upper="1" velocity="0" effort="10"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="fore"/><child link="tool0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.2" velocity="0.5" effort="10"/>
  </joint>
  <transmission name="t1"/>
</robot>
"#;

    #[test]
    fn chain_of_revolute_continuous_prismatic_and_fixed() {
        let d = ok(ARM, None);
        assert_eq!(d.name, "arm");
        assert_eq!(d.source, Path::new(FILE));
        assert_eq!(d.task, TaskKind::Position);
        let names: Vec<&str> = d.joints.iter().map(|j| j.name.as_str()).collect();
        assert_eq!(names, ["shoulder", "elbow", "slide"]);
        assert_eq!(d.joints[0].kind, JointKind::Revolute);
        assert_eq!(d.joints[1].kind, JointKind::Revolute);
        assert_eq!(d.joints[2].kind, JointKind::Prismatic);
        assert_eq!(
            d.joints[0].limits,
            JointLimits {
                position: Some([-2.0, 2.5]),
                velocity: Some(1.5),
                ..JointLimits::default()
            }
        );
        // continuous: no position limits; velocity 0 means none
        assert_eq!(d.joints[1].limits, JointLimits::default());
        assert_eq!(d.joints[2].limits.position, Some([0.0, 0.2]));

        let mount =
            Transform::from_xyz_rpy([0.0, 0.0, 0.1], [0.0, 0.0, std::f64::consts::FRAC_PI_2]);
        let shoulder = Transform::from_xyz_rpy([0.0, 0.0, 0.3], [0.1, 0.2, 0.3]);
        assert_eq!(
            d.chain,
            vec![
                ChainStep::Fixed(mount.then(&shoulder)),
                ChainStep::Joint {
                    index: 0,
                    axis: [0.0, 0.0, 1.0],
                    offset: 0.0
                },
                ChainStep::Fixed(Transform::translation(0.4, 0.0, 0.0)),
                ChainStep::Joint {
                    index: 1,
                    axis: [1.0, 0.0, 0.0],
                    offset: 0.0
                },
                ChainStep::Joint {
                    index: 2,
                    axis: [0.0, 1.0, 0.0],
                    offset: 0.0
                },
            ]
        );
        let q = [0.7, -0.3, 0.15];
        let expected = mount
            .then(&shoulder)
            .then(&Transform::rot_z(q[0]))
            .then(&Transform::translation(0.4, 0.0, 0.0))
            .then(&Transform::rot_x(q[1]))
            .then(&Transform::translation(0.0, q[2], 0.0));
        assert_close(&eval_chain(&d, &q), &expected);
        assert_close(&axis_angle([0.0, 0.0, 1.0], 0.4), &Transform::rot_z(0.4));

        assert_eq!(d.inertials.len(), 2);
        assert_eq!(d.inertials[0].link, "base");
        assert_eq!(d.inertials[0].mass, 2.5);
        assert_eq!(
            d.inertials[0].origin,
            Transform::translation(0.0, 0.0, 0.05)
        );
        assert_eq!(d.inertials[0].inertia, [0.1, 0.0, 0.0, 0.2, 0.0, 0.3]);
        assert_eq!(d.inertials[1].link, "tool0");
        assert_eq!(d.inertials[1].inertia, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    }

    #[test]
    fn task_from_dof_or_options() {
        let links = ["l0", "l1", "l2", "l3", "l4", "l5", "l6"];
        let joints: String = (1..7)
            .map(|i| joint(&format!("j{i}"), "revolute", links[i - 1], links[i], ""))
            .collect();
        let text = robot(&links, &joints);
        assert_eq!(ok(&text, None).task, TaskKind::Pose);
        assert_eq!(ok(&text, Some("l5")).task, TaskKind::Position);
        let options = LoadOptions {
            tip: None,
            task: Some(TaskKind::Position),
        };
        assert!(
            matches!(parse(&text, Path::new(FILE), &options), Ok(d) if d.task == TaskKind::Position)
        );
    }

    const TREE: &str = r#"<robot name="tree">
  <link name="base"/>
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <joint name="ja" type="revolute"><parent link="base"/><child link="a"/></joint>
  <joint name="jb" type="revolute"><parent link="a"/><child link="b"/><origin xyz="1 0 0"/></joint>
  <joint name="jc" type="prismatic"><parent link="a"/><child link="c"/><origin xyz="0 1 0"/></joint>
</robot>
"#;

    #[test]
    fn tip_selection() {
        check_err(
            TREE,
            None,
            ErrorKind::Structure,
            None,
            "several leaf links (\"b\", \"c\"): pass the tip",
        );
        let d = ok(TREE, Some("c"));
        let names: Vec<&str> = d.joints.iter().map(|j| j.name.as_str()).collect();
        assert_eq!(names, ["ja", "jc"]);
        assert_eq!(
            d.chain[1],
            ChainStep::Fixed(Transform::translation(0.0, 1.0, 0.0))
        );
        let d = ok(TREE, Some("b"));
        let names: Vec<&str> = d.joints.iter().map(|j| j.name.as_str()).collect();
        assert_eq!(names, ["ja", "jb"]);
        let d = ok(TREE, Some("a"));
        assert_eq!(d.dof(), 1);
    }

    #[test]
    fn unknown_tip() {
        check_err(
            TREE,
            Some("gripper"),
            ErrorKind::TipNotFound,
            None,
            "\"gripper\"",
        );
    }

    #[test]
    fn cycle() {
        let text = robot(
            &["a", "b"],
            &(joint("j1", "revolute", "a", "b", "") + &joint("j2", "revolute", "b", "a", "")),
        );
        check_err(
            &text,
            None,
            ErrorKind::Structure,
            None,
            "the links form a cycle",
        );
        // a root, plus a detached loop c -> d -> c
        let joints = joint("j1", "revolute", "a", "b", "")
            + &joint("j2", "revolute", "c", "d", "")
            + &joint("j3", "revolute", "d", "c", "");
        let text = robot(&["a", "b", "c", "d"], &joints);
        check_err(
            &text,
            None,
            ErrorKind::Structure,
            Some(5),
            "the links form a cycle: \"c\", \"d\"",
        );
    }

    #[test]
    fn second_root() {
        let text = robot(&["a", "b", "c"], &joint("j1", "revolute", "a", "b", ""));
        check_err(
            &text,
            None,
            ErrorKind::Structure,
            Some(5),
            "link \"c\" is a second root",
        );
    }

    #[test]
    fn child_of_two_joints() {
        let joints = joint("j1", "revolute", "a", "c", "") + &joint("j2", "revolute", "b", "c", "");
        let text = robot(&["a", "b", "c"], &joints);
        check_err(
            &text,
            None,
            ErrorKind::Structure,
            Some(10),
            "link \"c\" is the child of two joints",
        );
    }

    #[test]
    fn undeclared_link() {
        let text = robot(&["a"], &joint("j1", "revolute", "a", "ghost", ""));
        check_err(
            &text,
            None,
            ErrorKind::Structure,
            Some(4),
            "child link \"ghost\" is not declared",
        );
    }

    #[test]
    fn malformed_numbers() {
        let origin = "    <origin\n      xyz=\"0 0 abc\"/>\n";
        let text = robot(&["a", "b"], &joint("j1", "revolute", "a", "b", origin));
        check_err(
            &text,
            None,
            ErrorKind::Value,
            Some(9),
            "xyz=\"0 0 abc\" of <origin> in joint \"j1\"",
        );
        let text = robot(
            &["a", "b"],
            &joint("j1", "revolute", "a", "b", "    <axis xyz=\"0 1\"/>\n"),
        );
        check_err(
            &text,
            None,
            ErrorKind::Value,
            Some(8),
            "must hold 3 numbers, found 2",
        );
        let limit = "    <limit lower=\"-1\" upper=\"1\" velocity=\"fast\" effort=\"1\"/>\n";
        let text = robot(&["a", "b"], &joint("j1", "revolute", "a", "b", limit));
        check_err(&text, None, ErrorKind::Value, Some(8), "velocity=\"fast\"");
        let limit = "    <limit lower=\"1\" upper=\"-1\"/>\n";
        let text = robot(&["a", "b"], &joint("j1", "revolute", "a", "b", limit));
        check_err(&text, None, ErrorKind::Value, Some(8), "reversed");
        let text = robot(
            &["a", "b"],
            &joint(
                "j1",
                "revolute",
                "a",
                "b",
                "    <origin rpy=\"0 NaN 0\"/>\n",
            ),
        );
        check_err(&text, None, ErrorKind::Value, Some(8), "finite");
    }

    #[test]
    fn zero_axis() {
        let text = robot(
            &["a", "b"],
            &joint("j1", "revolute", "a", "b", "    <axis xyz=\"0 0 0\"/>\n"),
        );
        check_err(&text, None, ErrorKind::Value, Some(8), "zero vector");
    }

    #[test]
    fn unknown_joint_type() {
        let text = robot(
            &["a", "b", "c"],
            &(joint("j1", "revolute", "a", "b", "") + &joint("j2", "floating", "b", "c", "")),
        );
        check_err(
            &text,
            None,
            ErrorKind::JointType,
            Some(10),
            "unsupported joint type \"floating\"",
        );
        let text = robot(&["a", "b"], &joint("j1", "planar", "a", "b", ""));
        check_err(&text, None, ErrorKind::JointType, Some(5), "\"planar\"");
    }

    #[test]
    fn missing_pieces_and_syntax() {
        check_err(
            "<robot name=\"x\">\n  <link name=\"a\">\n</robot>\n",
            None,
            ErrorKind::Syntax,
            Some(3),
            "malformed XML",
        );
        check_err(
            "<robot name=\"x\">\n</robot>\n",
            None,
            ErrorKind::Missing,
            Some(1),
            "no <link>",
        );
        check_err(
            "<model/>",
            None,
            ErrorKind::Format,
            Some(1),
            "expected <robot>",
        );
        let text = robot(
            &["a", "b"],
            "  <joint name=\"j\" type=\"revolute\">\n    <parent link=\"a\"/>\n  </joint>\n",
        );
        check_err(&text, None, ErrorKind::Missing, Some(5), "no <child>");
        let text = robot(&["a", "b"], &joint("j1", "fixed", "a", "b", ""));
        check_err(
            &text,
            None,
            ErrorKind::Structure,
            Some(5),
            "no movable joints",
        );
    }

    #[test]
    fn mimic_joints_on_the_chain_are_refused() {
        let mimic = "    <mimic joint=\"j1\" multiplier=\"-1\" offset=\"0.1\"/>\n";
        let chain = format!(
            "{}{}",
            joint("j1", "revolute", "a", "b", ""),
            joint("j2", "revolute", "b", "c", mimic)
        );
        let text = robot(&["a", "b", "c"], &chain);
        check_err(
            &text,
            None,
            ErrorKind::Unsupported,
            Some(13),
            "joint \"j2\" on the chain to \"c\" follows joint \"j1\" (<mimic>)",
        );
        // Ending the chain before it leaves the mimic joint off the chain.
        let d = ok(&text, Some("b"));
        assert_eq!(d.dof(), 1);
        // A mimic joint off the chain (a second gripper finger) is fine.
        let fingers = format!(
            "{}{}",
            joint("j1", "prismatic", "a", "b", ""),
            joint("j2", "prismatic", "a", "c", mimic)
        );
        let d = ok(&robot(&["a", "b", "c"], &fingers), Some("b"));
        let names: Vec<&str> = d.joints.iter().map(|j| j.name.as_str()).collect();
        assert_eq!(names, ["j1"]);
        // A fixed joint's <mimic> has nothing to follow.
        let fixed = format!(
            "{}{}",
            joint("j1", "revolute", "a", "b", ""),
            joint("j2", "fixed", "b", "c", mimic)
        );
        assert_eq!(ok(&robot(&["a", "b", "c"], &fixed), None).dof(), 1);
    }
}
