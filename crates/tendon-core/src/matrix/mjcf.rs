//! Reading the structure matrix of an MJCF model (MuJoCo's XML format): its `<fixed>` tendons.
//!
//! A fixed tendon has the length `L = Σ_i coef_i q_i`, so `dL/dq = coef`. With `tendon`'s
//! convention (pulling forces `f ≥ 0`, `τ = Aᵀ f`, Ludvig eq 10) a pulling force shortens the
//! tendon, hence `dL/dq = −A` and `A = −coef`. Columns are the model's scalar joints (`hinge` and
//! `slide`, each one degree of freedom) in MuJoCo's order (bodies depth-first, joints of a body
//! in document order); rows are the fixed tendons in document order. Joint and tendon names are
//! carried (an unnamed one is called `joint{k}` / `tendon{k}`, 1-based).
//!
//! Spatial tendons have configuration-dependent moment arms (wrapping): they are refused with a
//! pointer to the Python `tendon.from_mujoco`, which reads them from MuJoCo itself.

use super::StructureMatrix;
use crate::error::{Result, TendonError};
use roxmltree::{Document, Node};
use std::collections::HashMap;

/// True when `text` looks like XML (its first non-blank character is `<`).
pub fn looks_like_xml(text: &str) -> bool {
    text.trim_start().starts_with('<')
}

/// The kind of a MuJoCo joint, as far as a fixed tendon cares.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum JointKind {
    /// `hinge` or `slide`: one degree of freedom, a column of A.
    Scalar,
    /// `ball` or `free`: not a column; a fixed tendon over it is an error.
    NonScalar(&'static str),
}

/// A joint of the model: its kind and its column (scalar joints only).
struct Joint {
    kind: JointKind,
    column: Option<usize>,
}

/// Parses MJCF `text` into the structure matrix of its `<fixed>` tendons; `source_name` names
/// the file in errors, which also give the line and the element at fault.
pub fn parse_mjcf(text: &str, source_name: &str) -> Result<StructureMatrix> {
    let doc = Document::parse(text).map_err(|e| TendonError::Parse {
        source_name: source_name.into(),
        line: e.pos().row as usize,
        message: format!("malformed XML: {e}"),
    })?;
    let err = |node: Node, message: String| TendonError::Parse {
        source_name: source_name.into(),
        line: doc.text_pos_at(node.range().start).row as usize,
        message: format!("{}: {message}", describe(node)),
    };
    let root = doc.root_element();
    if root.tag_name().name() != "mujoco" {
        return Err(err(
            root,
            "the root element is not <mujoco> (not an MJCF model)".into(),
        ));
    }
    if let Some(inc) = root.descendants().find(|n| n.has_tag_name("include")) {
        return Err(err(
            inc,
            "included files are not read: pass the MJCF file that holds the joints and tendons"
                .into(),
        ));
    }
    let classes = DefaultClasses::new(root);
    let mut joints: HashMap<String, Joint> = HashMap::new();
    let mut names = Vec::new();
    for body in bodies_depth_first(root) {
        for j in
            body_elements(body).filter(|n| n.has_tag_name("joint") || n.has_tag_name("freejoint"))
        {
            let kind = if j.has_tag_name("freejoint") {
                JointKind::NonScalar("free")
            } else {
                match classes.joint_type(j).as_str() {
                    "hinge" | "slide" => JointKind::Scalar,
                    "ball" => JointKind::NonScalar("ball"),
                    "free" => JointKind::NonScalar("free"),
                    other => return Err(err(j, format!("unknown joint type \"{other}\""))),
                }
            };
            let column = (kind == JointKind::Scalar).then(|| {
                names.push(
                    j.attribute("name")
                        .map_or_else(|| format!("joint{}", names.len() + 1), str::to_string),
                );
                names.len() - 1
            });
            if let Some(name) = j.attribute("name") {
                joints.insert(name.to_string(), Joint { kind, column });
            }
        }
    }
    let sections: Vec<Node> = root
        .children()
        .filter(|n| n.has_tag_name("tendon"))
        .collect();
    let tendons: Vec<Node> = sections
        .iter()
        .flat_map(|s| s.children().filter(Node::is_element))
        .collect();
    if tendons.is_empty() {
        return Err(err(
            sections.first().copied().unwrap_or(root),
            "no tendons: the structure matrix of an MJCF model is read from its <tendon><fixed> elements"
                .into(),
        ));
    }
    let n = names.len();
    let mut rows = Vec::with_capacity(tendons.len());
    let mut tendon_names = Vec::with_capacity(tendons.len());
    for t in &tendons {
        match t.tag_name().name() {
            "fixed" => {}
            "spatial" => {
                return Err(err(
                    *t,
                    "spatial tendons have configuration-dependent moment arms and are not read here: load the model in MuJoCo and use the Python tendon.from_mujoco(model, data)".into(),
                ));
            }
            other => return Err(err(*t, format!("unknown tendon element <{other}>"))),
        }
        let mut row = vec![0.0; n];
        for e in t.children().filter(Node::is_element) {
            if !e.has_tag_name("joint") {
                return Err(err(
                    e,
                    format!(
                        "a fixed tendon holds <joint> elements only, not <{}>",
                        e.tag_name().name()
                    ),
                ));
            }
            let name = e
                .attribute("joint")
                .ok_or_else(|| err(e, "the attribute joint is missing".into()))?;
            let joint = joints
                .get(name)
                .ok_or_else(|| err(e, format!("no joint named \"{name}\" in the model")))?;
            let column = match joint.kind {
                JointKind::Scalar => joint.column.expect("scalar joints have a column"),
                JointKind::NonScalar(kind) => {
                    return Err(err(
                        e,
                        format!(
                            "joint \"{name}\" is a {kind} joint; a fixed tendon needs scalar (hinge or slide) joints"
                        ),
                    ));
                }
            };
            let raw = e
                .attribute("coef")
                .ok_or_else(|| err(e, "the attribute coef is missing".into()))?;
            let coef: f64 = raw
                .trim()
                .parse()
                .ok()
                .filter(|c: &f64| c.is_finite())
                .ok_or_else(|| err(e, format!("coef \"{raw}\" is not a finite number")))?;
            row[column] -= coef;
        }
        if n == 0 {
            return Err(err(*t, "the model has no hinge or slide joints".into()));
        }
        tendon_names.push(
            t.attribute("name")
                .map_or_else(|| format!("tendon{}", rows.len() + 1), str::to_string),
        );
        rows.push(row);
    }
    let mut a = StructureMatrix::from_rows_named(&rows, source_name)?;
    a.name = root.attribute("model").map(str::to_string);
    a.set_joint_names(Some(names))?;
    a.set_tendon_names(Some(tendon_names))?;
    Ok(a)
}

/// `<tag name="...">` (or `<tag>`), for messages.
fn describe(node: Node) -> String {
    match node.attribute("name") {
        Some(name) => format!("<{} name=\"{name}\">", node.tag_name().name()),
        None => format!("<{}>", node.tag_name().name()),
    }
}

/// The `<worldbody>` sections and every `<body>` below them, depth first (MuJoCo's body order).
fn bodies_depth_first<'a, 'i>(root: Node<'a, 'i>) -> Vec<Node<'a, 'i>> {
    fn visit<'a, 'i>(node: Node<'a, 'i>, out: &mut Vec<Node<'a, 'i>>) {
        out.push(node);
        for child in body_elements(node).filter(|c| c.has_tag_name("body")) {
            visit(child, out);
        }
    }
    let mut out = Vec::new();
    for world in root.children().filter(|n| n.has_tag_name("worldbody")) {
        visit(world, &mut out);
    }
    out
}

/// The element children of a body, looking through `<frame>` elements (which group without
/// being bodies), in document order.
fn body_elements<'a, 'i>(body: Node<'a, 'i>) -> impl Iterator<Item = Node<'a, 'i>> {
    let mut out = Vec::new();
    fn walk<'a, 'i>(node: Node<'a, 'i>, out: &mut Vec<Node<'a, 'i>>) {
        for c in node.children().filter(Node::is_element) {
            if c.has_tag_name("frame") {
                walk(c, out);
            } else {
                out.push(c);
            }
        }
    }
    walk(body, &mut out);
    out.into_iter()
}

/// The `<default>` classes: each class's parent and the joint `type` it sets, for resolving the
/// type of a `<joint>` without its own `type` attribute.
struct DefaultClasses {
    /// class → (parent class, joint type set by this class).
    classes: HashMap<String, ClassEntry>,
}

/// A default class's parent class and the joint type it sets.
type ClassEntry = (Option<String>, Option<String>);

impl DefaultClasses {
    fn new(root: Node) -> Self {
        fn visit(node: Node, parent: Option<&str>, out: &mut HashMap<String, ClassEntry>) {
            let name = node
                .attribute("class")
                .unwrap_or(if parent.is_none() { "main" } else { "" })
                .to_string();
            let joint_type = node
                .children()
                .find(|c| c.has_tag_name("joint"))
                .and_then(|j| j.attribute("type"))
                .map(str::to_string);
            out.insert(name.clone(), (parent.map(str::to_string), joint_type));
            for c in node.children().filter(|c| c.has_tag_name("default")) {
                visit(c, Some(&name), out);
            }
        }
        let mut classes = HashMap::new();
        for d in root.children().filter(|n| n.has_tag_name("default")) {
            visit(d, None, &mut classes);
        }
        DefaultClasses { classes }
    }

    /// The type of joint element `j`: its own attribute, else its class chain (its `class`, the
    /// nearest enclosing `childclass`, or `main`), else `hinge`.
    fn joint_type(&self, j: Node) -> String {
        if let Some(t) = j.attribute("type") {
            return t.to_string();
        }
        let class = j.attribute("class").or_else(|| {
            j.ancestors()
                .skip(1)
                .find_map(|a| a.attribute("childclass"))
        });
        let mut current = Some(class.unwrap_or("main").to_string());
        while let Some(c) = current {
            match self.classes.get(&c) {
                Some((_, Some(t))) => return t.clone(),
                Some((parent, None)) => current = parent.clone(),
                None => break,
            }
        }
        "hinge".into()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FINGER: &str = r#"<mujoco model="f">
  <default><default class="ball"><joint type="ball"/></default></default>
  <worldbody>
    <body name="b1"><joint name="j1"/>
      <body name="b2"><joint name="j2" type="slide"/>
        <body name="b3" childclass="ball"><joint name="j3"/></body>
      </body>
    </body>
  </worldbody>
  <tendon>
    <fixed name="t1"><joint joint="j1" coef="-0.01"/><joint joint="j2" coef="0.005"/></fixed>
    <fixed name="t2"><joint joint="j2" coef="-2"/></fixed>
  </tendon>
</mujoco>"#;

    #[test]
    fn fixed_tendons_give_minus_coef_with_names() {
        let a = parse_mjcf(FINGER, "f.xml").unwrap();
        assert_eq!(a.to_rows(), vec![vec![0.01, -0.005], vec![0.0, 2.0]]);
        assert_eq!(a.joint_names, Some(vec!["j1".into(), "j2".into()]));
        assert_eq!(a.tendon_names, Some(vec!["t1".into(), "t2".into()]));
        assert_eq!(a.name.as_deref(), Some("f"));
    }

    #[test]
    fn errors_name_file_line_and_element() {
        let e = parse_mjcf("<mujoco><worldbody></mujoco>", "bad.xml").unwrap_err();
        assert!(e.to_string().starts_with("bad.xml:1: malformed XML"), "{e}");
        let over_ball = FINGER.replace(r#"coef="-2""#, r#"coef="-2"/><joint joint="j3" coef="1""#);
        let e = parse_mjcf(&over_ball, "f.xml").unwrap_err().to_string();
        assert!(
            e.starts_with("f.xml:12: <joint>: joint \"j3\" is a ball joint"),
            "{e}"
        );
        let e = parse_mjcf("<mujoco><worldbody/><tendon/></mujoco>", "e.xml")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("e.xml:1: <tendon>: no tendons"), "{e}");
        let spatial = FINGER.replace(
            "<fixed name=\"t2\">",
            "<spatial name=\"s\"><site site=\"x\"/></spatial><fixed name=\"t2\">",
        );
        let e = parse_mjcf(&spatial, "s.xml").unwrap_err().to_string();
        assert!(
            e.contains("<spatial name=\"s\">") && e.contains("tendon.from_mujoco"),
            "{e}"
        );
        let e = parse_mjcf(
            &FINGER.replace("\"j2\" coef=\"-2\"", "\"j9\" coef=\"-2\""),
            "f.xml",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("no joint named \"j9\""), "{e}");
        let e = parse_mjcf("<svg/>", "x.xml").unwrap_err().to_string();
        assert!(e.contains("<svg>: the root element is not <mujoco>"), "{e}");
    }
}
