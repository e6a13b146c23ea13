//! The URDF reader: one non-recursive pass of `quick-xml` over the text, which checks every
//! element and attribute it reads and records what the model is built from.
//!
//! What the model is built from is exactly what this pass checked: there is no second parser
//! (urdf-rs, used before, matched local names, so `<x:joint>`, `x:xyz="…"` and attributes
//! written as child elements, `<origin><xyz>…</xyz></origin>`, reached the model past every
//! check). The pass bounds size, depth and element count; refuses namespace prefixes, child
//! elements and text where URDF has none; parses every number it reads (exactly as written:
//! `xyz="1 abc 2 3"` is an error, not `[1, 2, 3]`); and records where each link and joint
//! starts so that later, semantic errors are located too. Line and column are counted
//! incrementally (each byte once), attribute duplicates through a hash set.

// `LoadError` carries the file, line, column and the names at fault (about 140 bytes): a model
// file is read once, so returning it by value costs nothing that matters.
#![allow(clippy::result_large_err)]

use super::error::{excerpt, LinkRole, LoadError, Position};
use super::{Attr, Cursor};
use crate::error::NameKind;
use quick_xml::events::{BytesStart, Event};
use std::collections::{HashMap, HashSet};

/// Largest URDF accepted, in bytes (a human or robot model is far below: the gait skeleton is
/// 7 kB, large robot descriptions a few MB).
pub const MAX_URDF_BYTES: usize = 16 * 1024 * 1024;
/// Deepest XML element nesting accepted: the pass itself does not recurse, the bound keeps its
/// stack of open elements small; a URDF needs 5 levels (robot/link/visual/geometry/box).
pub const MAX_XML_DEPTH: usize = 64;
/// Most XML elements accepted.
pub const MAX_XML_ELEMENTS: usize = 200_000;
/// Largest magnitude accepted for a finite number in the file (SI units: no body part is
/// 10⁹ m away or heavy), so that no product the algorithms form can overflow.
pub const MAX_MAGNITUDE: f64 = 1e9;

type Result<T> = std::result::Result<T, LoadError>;

/// 1-based line and column.
pub(super) type Pos = (usize, usize);

pub(super) fn to_position((line, column): Pos) -> Position {
    Position { line, column }
}

/// An `<origin>` as written (absent attributes are zero).
#[derive(Clone, Debug, Default)]
pub(super) struct PoseRec {
    pub xyz: [f64; 3],
    pub rpy: [f64; 3],
    /// `quat_xyzw`, when given instead of `rpy`.
    pub quat: Option<[f64; 4]>,
}

/// A link's `<inertial>`.
#[derive(Clone, Debug, Default)]
pub(super) struct InertialRec {
    pub at: Pos,
    pub origin: PoseRec,
    pub mass: f64,
    /// ixx, ixy, ixz, iyy, iyz, izz.
    pub inertia: [f64; 6],
}

/// A `<link>`.
#[derive(Clone, Debug, Default)]
pub(super) struct LinkRec {
    pub name: String,
    pub at: Pos,
    pub inertial: Option<InertialRec>,
}

/// A joint's `<limit>`: lower and upper as written (absent: 0, URDF's default).
#[derive(Clone, Debug, Default)]
pub(super) struct LimitRec {
    pub lower: f64,
    pub upper: f64,
}

/// A joint's `<mimic>`.
#[derive(Clone, Debug, Default)]
pub(super) struct MimicRec {
    pub joint: String,
    pub multiplier: Option<f64>,
    pub offset: Option<f64>,
}

/// A `<joint>`.
#[derive(Clone, Debug, Default)]
pub(super) struct JointRec {
    pub name: String,
    pub kind: String,
    pub at: Pos,
    pub origin: PoseRec,
    pub parent: String,
    pub child: String,
    /// The axis and where its element starts.
    pub axis: Option<([f64; 3], Pos)>,
    pub limit: Option<LimitRec>,
    pub mimic: Option<MimicRec>,
}

/// What the pass read: the robot's name, links and joints in file order.
#[derive(Debug, Default)]
pub(super) struct Scan {
    pub name: String,
    /// Where `<robot>` starts.
    pub at: Pos,
    pub links: Vec<LinkRec>,
    pub joints: Vec<JointRec>,
    pub link_index: HashMap<String, usize>,
    pub joint_index: HashMap<String, usize>,
}

impl Scan {
    /// Where the link `name` starts (its `<inertial>` with `inertial`), else the robot.
    pub(super) fn link_at(&self, name: &str, inertial: bool) -> Position {
        let p = self.link_index.get(name).map(|&i| {
            let l = &self.links[i];
            match (&l.inertial, inertial) {
                (Some(inr), true) => inr.at,
                _ => l.at,
            }
        });
        to_position(p.unwrap_or(self.at))
    }
    /// Where the joint `name` starts, else the robot.
    pub(super) fn joint_at(&self, name: &str) -> Position {
        let p = self.joint_index.get(name).map(|&j| self.joints[j].at);
        to_position(p.unwrap_or(self.at))
    }
}

/// Joint types URDF defines.
const JOINT_TYPES: [&str; 7] = [
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
    "spherical",
];
/// Joint types that need an `<axis>` (URDF's default x is never what a file that omits it
/// means for these).
const AXIS_TYPES: [&str; 4] = ["revolute", "continuous", "prismatic", "planar"];
/// Geometry shapes URDF defines.
const SHAPES: [&str; 5] = ["box", "cylinder", "capsule", "sphere", "mesh"];

/// The numeric attributes of an element at `path` (names from the root, the element last):
/// `(attribute, how many numbers, infinities allowed)`.
fn numeric_attributes(path: &[&str]) -> &'static [(&'static str, usize, bool)] {
    const POSE: &[(&str, usize, bool)] = &[
        ("xyz", 3, false),
        ("rpy", 3, false),
        ("quat_xyzw", 4, false),
    ];
    match path {
        ["robot", "link", "inertial", "origin"]
        | ["robot", "link", "visual" | "collision", "origin"]
        | ["robot", "joint", "origin"] => POSE,
        ["robot", "link", "inertial", "mass"] => &[("value", 1, false)],
        ["robot", "link", "inertial", "inertia"] => &[
            ("ixx", 1, false),
            ("ixy", 1, false),
            ("ixz", 1, false),
            ("iyy", 1, false),
            ("iyz", 1, false),
            ("izz", 1, false),
        ],
        ["robot", "link", "visual" | "collision", "geometry", shape] => match *shape {
            "box" => &[("size", 3, false)],
            "cylinder" | "capsule" => &[("radius", 1, false), ("length", 1, false)],
            "sphere" => &[("radius", 1, false)],
            "mesh" => &[("scale", 3, false)],
            _ => &[],
        },
        ["robot", "material", "color"] | ["robot", "link", "visual", "material", "color"] => {
            &[("rgba", 4, false)]
        }
        ["robot", "joint", "axis"] => &[("xyz", 3, false)],
        // Infinite limits mean "no limit" (URDF 1.2 writes them so).
        ["robot", "joint", "limit"] => &[
            ("lower", 1, true),
            ("upper", 1, true),
            ("effort", 1, true),
            ("velocity", 1, true),
            ("acceleration", 1, true),
            ("deceleration", 1, true),
            ("jerk", 1, true),
        ],
        ["robot", "joint", "dynamics"] => &[("damping", 1, false), ("friction", 1, false)],
        ["robot", "joint", "mimic"] => &[("multiplier", 1, false), ("offset", 1, false)],
        ["robot", "joint", "safety_controller"] => &[
            ("soft_lower_limit", 1, true),
            ("soft_upper_limit", 1, true),
            ("k_position", 1, false),
            ("k_velocity", 1, false),
        ],
        ["robot", "joint", "calibration"] => &[("rising", 1, false), ("falling", 1, false)],
        _ => &[],
    }
}

/// Child elements that may appear at most once under the element at `path`.
fn single_children(path: &[&str]) -> &'static [&'static str] {
    match path {
        ["robot", "link"] => &["inertial"],
        ["robot", "link", "inertial"] => &["origin", "mass", "inertia"],
        ["robot", "link", "visual" | "collision"] => &["origin", "geometry"],
        ["robot", "link", "visual" | "collision", "geometry"] => &SHAPES,
        ["robot", "joint"] => &[
            "origin",
            "parent",
            "child",
            "axis",
            "limit",
            "dynamics",
            "mimic",
            "safety_controller",
            "calibration",
        ],
        _ => &[],
    }
}

/// Whether the element at `path` is one the reader knows (its attributes, children and text
/// are checked); everything under other elements (`<gazebo>`, `<transmission>`, extensions)
/// is skipped unread.
fn known(path: &[&str]) -> bool {
    match path {
        ["robot"] | ["robot", "link" | "joint" | "material"] => true,
        ["robot", "link", "inertial" | "visual" | "collision"] => true,
        ["robot", "link", "inertial", "origin" | "mass" | "inertia"] => true,
        ["robot", "link", "visual" | "collision", "origin" | "geometry"] => true,
        ["robot", "link", "visual", "material"] => true,
        ["robot", "link", "visual" | "collision", "geometry", shape] => SHAPES.contains(shape),
        ["robot", "material", "color" | "texture"] => true,
        ["robot", "link", "visual", "material", "color" | "texture"] => true,
        ["robot", "joint", part] => matches!(
            *part,
            "origin"
                | "parent"
                | "child"
                | "axis"
                | "limit"
                | "dynamics"
                | "mimic"
                | "safety_controller"
                | "calibration"
        ),
        _ => false,
    }
}

/// Whether a known element holds only attributes (no child elements in URDF).
fn is_leaf(path: &[&str]) -> bool {
    match path.last() {
        Some(&"geometry") | Some(&"material") => false,
        Some(&last) => {
            known(path)
                && !matches!(
                    last,
                    "robot" | "link" | "joint" | "inertial" | "visual" | "collision"
                )
        }
        None => false,
    }
}

/// A number's text as a message shows it (long tokens shortened).
fn token_text(token: &str) -> String {
    excerpt(token)
}

/// Parses a whitespace-separated list of exactly `n` numbers.
fn parse_numbers(text: &str, n: usize, allow_inf: bool) -> std::result::Result<Vec<f64>, String> {
    let mut out = Vec::with_capacity(n);
    for token in text.split_whitespace() {
        let v: f64 = token
            .parse()
            .map_err(|_| format!("has '{}', which is not a number", token_text(token)))?;
        if v.is_nan() || (!allow_inf && v.is_infinite()) {
            return Err(format!("has '{}', which is not finite", token_text(token)));
        }
        if v.is_finite() && v.abs() > MAX_MAGNITUDE {
            // Finite but absurd: m·c² and the algorithms' products would overflow.
            return Err(format!(
                "has '{}', larger in magnitude than {MAX_MAGNITUDE:e}",
                token_text(token)
            ));
        }
        out.push(v);
        if out.len() > n {
            break;
        }
    }
    if out.len() != n {
        let count = if out.len() > n {
            format!("more than {n} numbers")
        } else {
            format!(
                "{} number{}",
                out.len(),
                if out.len() == 1 { "" } else { "s" }
            )
        };
        return Err(format!("has {count}, expected {n}"));
    }
    Ok(out)
}

/// One open element.
struct Open {
    name: String,
    at: Pos,
    /// Single-occurrence children seen so far.
    seen: HashSet<&'static str>,
}

/// The link or joint being read.
enum Owner {
    None,
    Link(LinkRec),
    Joint(JointRec),
}

impl Owner {
    fn describe(&self) -> String {
        match self {
            Owner::None => "robot".to_string(),
            Owner::Link(l) => format!("link '{}'", l.name),
            Owner::Joint(j) => format!("joint '{}'", j.name),
        }
    }
}

/// The reader's state.
struct Reader<'f> {
    file: &'f str,
    out: Scan,
    stack: Vec<Open>,
    owner: Owner,
    seen_root: bool,
    /// (joint, role, link, place) for the check once every link is known.
    link_refs: Vec<(String, LinkRole, String, Pos)>,
}

impl Reader<'_> {
    fn xml(&self, at: Pos, message: String) -> LoadError {
        LoadError::Xml {
            file: self.file.to_string(),
            line: at.0,
            column: at.1,
            message,
        }
    }

    fn spelling(&self, at: Pos, element: String, what: String, fix: String) -> LoadError {
        LoadError::Spelling {
            file: self.file.to_string(),
            line: at.0,
            column: at.1,
            element,
            what,
            fix,
        }
    }

    /// The element at the top of the stack, as messages name it.
    fn parent_description(&self) -> String {
        match self.stack.len() {
            0 => "the document".to_string(),
            1 => "robot".to_string(),
            2 => self.owner.describe(),
            _ => format!(
                "<{}> of {}",
                self.stack.last().map_or("", |o| o.name.as_str()),
                self.owner.describe()
            ),
        }
    }
}

/// An attribute list read with checks (see [`super::read_attributes`]).
fn attributes<'a>(r: &Reader<'_>, e: &'a BytesStart<'a>, at: Pos) -> Result<Vec<Attr<'a>>> {
    super::read_attributes(e).map_err(|message| r.xml(at, message))
}

fn get<'v>(attrs: &'v [Attr<'_>], key: &str) -> Option<&'v str> {
    attrs
        .iter()
        .find(|(k, _)| k == key)
        .map(|(_, v)| v.as_ref())
}

/// Reads URDF text (`file` names it in errors).
pub(super) fn scan(xml: &str, file: &str) -> Result<Scan> {
    if xml.len() > MAX_URDF_BYTES {
        return Err(LoadError::TooLarge {
            file: file.to_string(),
            line: 1,
            column: 1,
            what: format!("{} bytes, above the {MAX_URDF_BYTES} byte bound", xml.len()),
        });
    }
    let mut cursor = Cursor::new(xml);
    let mut pos = |offset: usize| {
        let p = cursor.pos(offset);
        (p.line, p.column)
    };
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut r = Reader {
        file,
        out: Scan::default(),
        stack: Vec::new(),
        owner: Owner::None,
        seen_root: false,
        link_refs: Vec::new(),
    };
    let mut elements = 0usize;
    loop {
        let offset = usize::try_from(reader.buffer_position()).unwrap_or(usize::MAX);
        let event = match reader.read_event() {
            Ok(e) => e,
            Err(e) => {
                let at = pos(usize::try_from(reader.error_position()).unwrap_or(usize::MAX));
                return Err(r.xml(at, excerpt_message(&e.to_string())));
            }
        };
        let at = pos(offset);
        match event {
            Event::Start(_) | Event::Empty(_) => {
                let (e, empty) = match &event {
                    Event::Start(e) => (e, false),
                    Event::Empty(e) => (e, true),
                    _ => continue,
                };
                elements += 1;
                if elements > MAX_XML_ELEMENTS {
                    return Err(LoadError::TooLarge {
                        file: file.to_string(),
                        line: at.0,
                        column: at.1,
                        what: format!("more than {MAX_XML_ELEMENTS} elements"),
                    });
                }
                if r.stack.len() >= MAX_XML_DEPTH {
                    return Err(LoadError::TooLarge {
                        file: file.to_string(),
                        line: at.0,
                        column: at.1,
                        what: format!("elements nested deeper than {MAX_XML_DEPTH} levels"),
                    });
                }
                let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                let attrs = attributes(&r, e, at)?;
                open(&mut r, &name, &attrs, at)?;
                r.stack.push(Open {
                    name,
                    at,
                    seen: HashSet::new(),
                });
                if empty {
                    close(&mut r)?;
                }
            }
            Event::End(_) => close(&mut r)?,
            Event::DocType(_) => {
                return Err(r.xml(
                    at,
                    "document type declarations (<!DOCTYPE …>) are not accepted in a URDF".into(),
                ))
            }
            Event::Text(t) if !t.iter().all(|b| b.is_ascii_whitespace()) => {
                if r.stack.is_empty() {
                    return Err(r.xml(at, "text outside the root element".into()));
                }
                text_inside(&r, at)?;
            }
            Event::CData(_) | Event::GeneralRef(_) => {
                if r.stack.is_empty() {
                    return Err(r.xml(at, "text outside the root element".into()));
                }
                text_inside(&r, at)?;
            }
            Event::Eof => break,
            _ => {}
        }
    }
    let end = pos(xml.len());
    if let Some(open) = r.stack.last() {
        return Err(r.xml(end, format!("element <{}> is never closed", open.name)));
    }
    if !r.seen_root {
        return Err(r.xml(end, "no root element (empty document)".into()));
    }
    for (joint, role, link, (line, column)) in std::mem::take(&mut r.link_refs) {
        if !r.out.link_index.contains_key(&link) {
            return Err(LoadError::UnknownLink {
                file: file.to_string(),
                line,
                column,
                joint,
                role,
                link,
            });
        }
    }
    Ok(r.out)
}

/// A parser message on one line (quick-xml's messages may quote the text).
fn excerpt_message(message: &str) -> String {
    message.replace('\n', "\\n").replace('\r', "\\r")
}

/// Text (not whitespace) inside an element: refused where URDF has none (in the elements the
/// reader knows), skipped elsewhere.
fn text_inside(r: &Reader<'_>, at: Pos) -> Result<()> {
    let path: Vec<&str> = r.stack.iter().map(|o| o.name.as_str()).collect();
    if known(&path) {
        return Err(r.spelling(
            at,
            r.parent_description(),
            "text".into(),
            "URDF elements hold attributes and child elements only (e.g. <mass value=\"1\"/>)"
                .into(),
        ));
    }
    Ok(())
}

fn open(r: &mut Reader<'_>, name: &str, attrs: &[Attr<'_>], at: Pos) -> Result<()> {
    let (line, column) = at;
    let file = r.file;
    if r.stack.is_empty() {
        if r.seen_root {
            return Err(r.xml(at, format!("a second root element <{name}>")));
        }
        r.seen_root = true;
        if name != "robot" {
            return Err(LoadError::UnknownRoot {
                file: file.to_string(),
                line,
                column,
                found: name.to_string(),
            });
        }
        check_attribute_spelling(r, "<robot>".into(), attrs, at)?;
        r.out.name = get(attrs, "name").unwrap_or_default().to_string();
        r.out.at = at;
        return Ok(());
    }
    // Owned: the stack changes below (its top records the children seen).
    let parent_owned: Vec<String> = r.stack.iter().map(|o| o.name.clone()).collect();
    let parent_path: Vec<&str> = parent_owned.iter().map(String::as_str).collect();
    if !known(&parent_path) {
        // Inside an extension (<gazebo>, <transmission>, …): not read.
        return Ok(());
    }
    // Spellings the reader does not read: a prefix, or a child of an attribute-only element.
    if name.contains(':') {
        let local = name.rsplit(':').next().unwrap_or(name);
        return Err(r.spelling(
            at,
            r.parent_description(),
            format!("the namespace-prefixed element <{}>", excerpt(name)),
            format!(
                "URDF has no namespaces (readers that match local names would take it for <{}>, others skip it); write <{}> or remove it",
                excerpt(local),
                excerpt(local)
            ),
        ));
    }
    if is_leaf(&parent_path) {
        let parent = parent_path.last().copied().unwrap_or("");
        let is_attribute = numeric_attributes(&parent_path)
            .iter()
            .any(|(a, _, _)| *a == name)
            || matches!(name, "name" | "link" | "joint" | "filename" | "value");
        let fix = if is_attribute {
            format!(
                "URDF writes {} as an attribute: <{parent} {}=\"…\"/>",
                excerpt(name),
                excerpt(name)
            )
        } else {
            format!("<{parent}> has no child elements in URDF")
        };
        return Err(r.spelling(
            at,
            r.parent_description(),
            format!("the child element <{}>", excerpt(name)),
            fix,
        ));
    }
    let mut path = parent_path.clone();
    path.push(name);
    let is_known = known(&path);
    // At most one of some children.
    let single = single_children(&parent_path)
        .iter()
        .copied()
        .find(|&c| c == name);
    if let Some(single) = single {
        let element = r.parent_description();
        let seen_shape = parent_path.last() == Some(&"geometry")
            && r.stack
                .last()
                .is_some_and(|o| SHAPES.iter().any(|s| o.seen.contains(s)));
        let Some(parent) = r.stack.last_mut() else {
            return Ok(());
        };
        if seen_shape || !parent.seen.insert(single) {
            return Err(LoadError::DuplicateElement {
                file: file.to_string(),
                line,
                column,
                element,
                child: name.to_string(),
            });
        }
    }
    if !is_known {
        // An element URDF does not define here (e.g. <contact> in a link): skipped.
        return Ok(());
    }
    let element = if path.len() == 2 {
        format!("<{name}>")
    } else {
        format!("<{name}> of {}", r.owner.describe())
    };
    check_attribute_spelling(r, element.clone(), attrs, at)?;
    let required = |attribute: &str, element: String| -> Result<String> {
        match get(attrs, attribute) {
            Some(v) if !v.trim().is_empty() => Ok(v.to_string()),
            _ => Err(LoadError::MissingAttribute {
                file: file.to_string(),
                line,
                column,
                element,
                attribute: attribute.to_string(),
            }),
        }
    };
    // Numbers first: every numeric attribute parses, exactly.
    let mut values: HashMap<&'static str, Vec<f64>> = HashMap::new();
    for &(attribute, n, allow_inf) in numeric_attributes(&path) {
        if let Some(text) = get(attrs, attribute) {
            let v = parse_numbers(text, n, allow_inf).map_err(|reason| LoadError::BadNumber {
                file: file.to_string(),
                line,
                column,
                element: element.clone(),
                attribute: attribute.to_string(),
                text: excerpt(text),
                reason,
            })?;
            values.insert(attribute, v);
        }
    }
    let v3 = |key: &str| -> [f64; 3] { values.get(key).map_or([0.0; 3], |v| [v[0], v[1], v[2]]) };
    let v1 = |key: &str| -> Option<f64> { values.get(key).map(|v| v[0]) };
    let pose = || -> Result<PoseRec> {
        let quat = values.get("quat_xyzw").map(|v| [v[0], v[1], v[2], v[3]]);
        let bad_quat = |reason: &str| LoadError::BadNumber {
            file: file.to_string(),
            line,
            column,
            element: element.clone(),
            attribute: "quat_xyzw".into(),
            text: excerpt(get(attrs, "quat_xyzw").unwrap_or_default()),
            reason: reason.into(),
        };
        if quat.is_some() && values.contains_key("rpy") {
            return Err(bad_quat("is given together with rpy (write one of them)"));
        }
        if let Some(q) = quat {
            let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
            if n <= 1e-9 {
                return Err(bad_quat("has zero length, not a rotation"));
            }
        }
        Ok(PoseRec {
            xyz: v3("xyz"),
            rpy: v3("rpy"),
            quat,
        })
    };
    match path.as_slice() {
        ["robot", "link"] => {
            let n = required("name", "<link>".into())?;
            if r.out.link_index.contains_key(&n) {
                return Err(LoadError::DuplicateName {
                    file: file.to_string(),
                    line,
                    column,
                    kind: NameKind::Link,
                    name: n,
                });
            }
            r.owner = Owner::Link(LinkRec {
                name: n,
                at,
                inertial: None,
            });
        }
        ["robot", "joint"] => {
            let n = required("name", "<joint>".into())?;
            let kind = required("type", format!("joint '{n}'"))?;
            if r.out.joint_index.contains_key(&n) {
                return Err(LoadError::DuplicateName {
                    file: file.to_string(),
                    line,
                    column,
                    kind: NameKind::Joint,
                    name: n,
                });
            }
            if !JOINT_TYPES.contains(&kind.as_str()) {
                return Err(LoadError::UnsupportedJoint {
                    file: file.to_string(),
                    line,
                    column,
                    joint: n,
                    kind: excerpt(&kind),
                });
            }
            r.owner = Owner::Joint(JointRec {
                name: n,
                kind,
                at,
                ..JointRec::default()
            });
        }
        ["robot", "link", "inertial"] => {
            if let Owner::Link(l) = &mut r.owner {
                l.inertial = Some(InertialRec {
                    at,
                    ..InertialRec::default()
                });
            }
        }
        ["robot", "link", "inertial", "origin"] => {
            let p = pose()?;
            if let Owner::Link(LinkRec {
                inertial: Some(inr),
                ..
            }) = &mut r.owner
            {
                inr.origin = p;
            }
        }
        ["robot", "link", "inertial", "mass"] => {
            required("value", element.clone())?;
            if let Owner::Link(LinkRec {
                inertial: Some(inr),
                ..
            }) = &mut r.owner
            {
                inr.mass = v1("value").unwrap_or(0.0);
            }
        }
        ["robot", "link", "inertial", "inertia"] => {
            let keys = ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"];
            for a in keys {
                required(a, element.clone())?;
            }
            if let Owner::Link(LinkRec {
                inertial: Some(inr),
                ..
            }) = &mut r.owner
            {
                for (k, a) in keys.iter().enumerate() {
                    inr.inertia[k] = v1(a).unwrap_or(0.0);
                }
            }
        }
        ["robot", "joint", "origin"] => {
            let p = pose()?;
            if let Owner::Joint(j) = &mut r.owner {
                j.origin = p;
            }
        }
        ["robot", "joint", role @ ("parent" | "child")] => {
            let role = if *role == "parent" {
                LinkRole::Parent
            } else {
                LinkRole::Child
            };
            let link = required("link", element.clone())?;
            if let Owner::Joint(j) = &mut r.owner {
                r.link_refs.push((j.name.clone(), role, link.clone(), at));
                match role {
                    LinkRole::Parent => j.parent = link,
                    _ => j.child = link,
                }
            }
        }
        ["robot", "joint", "axis"] => {
            required("xyz", element.clone())?;
            if let Owner::Joint(j) = &mut r.owner {
                j.axis = Some((v3("xyz"), at));
            }
        }
        ["robot", "joint", "limit"] => {
            // URDF requires the velocity bound (urdfdom refuses a limit without it).
            required("velocity", element.clone())?;
            let (lower, upper) = (v1("lower").unwrap_or(0.0), v1("upper").unwrap_or(0.0));
            if let Owner::Joint(j) = &mut r.owner {
                if lower > upper {
                    return Err(LoadError::BadLimits {
                        file: file.to_string(),
                        line,
                        column,
                        joint: j.name.clone(),
                        lower,
                        upper,
                    });
                }
                j.limit = Some(LimitRec { lower, upper });
            }
        }
        ["robot", "joint", "mimic"] => {
            let joint = required("joint", element.clone())?;
            if let Owner::Joint(j) = &mut r.owner {
                j.mimic = Some(MimicRec {
                    joint,
                    multiplier: v1("multiplier"),
                    offset: v1("offset"),
                });
            }
        }
        ["robot", "material"] | ["robot", "link", "visual", "material"] => {
            required("name", element.clone())?;
        }
        ["robot", "material", "texture"] | ["robot", "link", "visual", "material", "texture"] => {
            required("filename", element.clone())?;
        }
        ["robot", "material", "color"] | ["robot", "link", "visual", "material", "color"] => {
            required("rgba", element.clone())?;
        }
        // Geometry is never used for dynamics, but a broken one is refused with its place.
        ["robot", "link", "visual" | "collision", "geometry", shape] => {
            let needed: &[&str] = match *shape {
                "box" => &["size"],
                "cylinder" | "capsule" => &["radius", "length"],
                "sphere" => &["radius"],
                "mesh" => &["filename"],
                _ => &[],
            };
            for &attribute in needed {
                required(attribute, element.clone())?;
            }
        }
        _ => {}
    }
    Ok(())
}

/// Refuses prefixed attributes (`x:xyz="…"`) on an element the reader knows; namespace
/// declarations (`xmlns`, `xmlns:x`) are fine.
fn check_attribute_spelling(
    r: &Reader<'_>,
    element: String,
    attrs: &[Attr<'_>],
    at: Pos,
) -> Result<()> {
    for (key, _) in attrs {
        if key == "xmlns" || key.starts_with("xmlns:") || !key.contains(':') {
            continue;
        }
        let local = key.rsplit(':').next().unwrap_or(key);
        return Err(r.spelling(
            at,
            element,
            format!("the namespace-prefixed attribute {}", excerpt(key)),
            format!(
                "URDF has no namespaces (readers that match local names would take it for {}, others skip it); write {}=\"…\" or remove it",
                excerpt(local),
                excerpt(local)
            ),
        ));
    }
    Ok(())
}

fn close(r: &mut Reader<'_>) -> Result<()> {
    let Some(open) = r.stack.pop() else {
        return Ok(());
    };
    let file = r.file;
    let (line, column) = open.at;
    let path: Vec<&str> = r
        .stack
        .iter()
        .map(|o| o.name.as_str())
        .chain(std::iter::once(open.name.as_str()))
        .collect();
    let missing = |element: String, missing: &str| LoadError::MissingElement {
        file: file.to_string(),
        line,
        column,
        element,
        missing: missing.to_string(),
    };
    match path.as_slice() {
        ["robot", "link", "inertial"] => {
            for m in ["mass", "inertia"] {
                if !open.seen.contains(m) {
                    return Err(missing(format!("<inertial> of {}", r.owner.describe()), m));
                }
            }
        }
        ["robot", "joint"] => {
            let owner = std::mem::replace(&mut r.owner, Owner::None);
            if let Owner::Joint(j) = owner {
                for m in ["parent", "child"] {
                    if !open.seen.contains(m) {
                        return Err(missing(format!("joint '{}'", j.name), m));
                    }
                }
                if j.axis.is_none() && AXIS_TYPES.contains(&j.kind.as_str()) {
                    return Err(LoadError::MissingAxis {
                        file: file.to_string(),
                        line,
                        column,
                        joint: j.name,
                        kind: j.kind,
                    });
                }
                r.out.joint_index.insert(j.name.clone(), r.out.joints.len());
                r.out.joints.push(j);
            }
        }
        ["robot", "link", "visual" | "collision"] if !open.seen.contains("geometry") => {
            return Err(missing(
                format!("<{}> of {}", open.name, r.owner.describe()),
                "geometry",
            ));
        }
        ["robot", "link", "visual" | "collision", "geometry"]
            if !SHAPES.iter().any(|s| open.seen.contains(s)) =>
        {
            return Err(missing(
                format!("<geometry> of {}", r.owner.describe()),
                "box>, <cylinder>, <capsule>, <sphere> or <mesh",
            ));
        }
        ["robot", "link"] => {
            let owner = std::mem::replace(&mut r.owner, Owner::None);
            if let Owner::Link(l) = owner {
                r.out.link_index.insert(l.name.clone(), r.out.links.len());
                r.out.links.push(l);
            }
        }
        _ => {}
    }
    Ok(())
}
