//! The pre-pass: one non-recursive pass of `quick-xml` over the text, before urdf-rs sees it.
//!
//! urdf-rs 0.10 checks almost nothing (the design notes list what it lets through): it
//! drops unparsable numbers from lists (`xyz="1 abc 2 3"` becomes `[1, 2, 3]`), defaults a
//! missing `<axis>` to x, accepts joints naming undefined links and any root element, and
//! recurses once per nesting level. This pass bounds size, depth and element count, checks the
//! structure that the rest of the loader relies on, parses every number urdf-rs will parse (so
//! the values it later returns are exactly the ones written) and records where each link and
//! joint starts, so that later, semantic errors can be located too.

use super::urdf::{MAX_MAGNITUDE, MAX_URDF_BYTES, MAX_XML_DEPTH, MAX_XML_ELEMENTS};
use crate::error::{Error, NameKind, Position, Result};
use quick_xml::events::{BytesStart, Event};
use std::collections::{HashMap, HashSet};

/// 1-based line and column.
pub(super) type Pos = (usize, usize);

/// Where a link's parts start.
#[derive(Clone, Debug, Default)]
pub(super) struct LinkPos {
    pub at: Pos,
    pub inertial: Option<Pos>,
}

/// Where a joint's parts start.
#[derive(Clone, Debug, Default)]
pub(super) struct JointPos {
    pub at: Pos,
    pub origin: Option<Pos>,
    pub axis: Option<Pos>,
    pub limit: Option<Pos>,
}

/// What the pre-pass learned.
#[derive(Debug, Default)]
pub(super) struct Scan {
    pub links: HashMap<String, LinkPos>,
    pub joints: HashMap<String, JointPos>,
}

impl Scan {
    /// Gives an error naming a link or joint the place where that element starts.
    pub(super) fn locate(&self, e: Error) -> Error {
        let pos = match &e {
            Error::UnknownLink { joint, .. } | Error::Unsupported { joint, .. } => {
                self.joints.get(joint).map(|j| j.at)
            }
            Error::BadAxis { joint, .. } | Error::MissingAxis { joint, .. } => {
                self.joints.get(joint).map(|j| j.axis.unwrap_or(j.at))
            }
            Error::BadLimits { joint, .. } => {
                self.joints.get(joint).map(|j| j.limit.unwrap_or(j.at))
            }
            Error::NonPhysicalInertia { link, .. } => {
                self.links.get(link).map(|l| l.inertial.unwrap_or(l.at))
            }
            Error::NonFinite { element, name, .. } => match *element {
                "joint" => self.joints.get(name).map(|j| j.origin.unwrap_or(j.at)),
                _ => self.links.get(name).map(|l| l.inertial.unwrap_or(l.at)),
            },
            Error::DuplicateName { kind, name, .. } => match *kind {
                NameKind::Joint => self.joints.get(name).map(|j| j.at),
                _ => self.links.get(name).map(|l| l.at),
            },
            _ => None,
        };
        let Some((line, column)) = pos else {
            return e;
        };
        let mut e = e;
        match &mut e {
            Error::UnknownLink { at, .. }
            | Error::Unsupported { at, .. }
            | Error::BadAxis { at, .. }
            | Error::MissingAxis { at, .. }
            | Error::BadLimits { at, .. }
            | Error::NonPhysicalInertia { at, .. }
            | Error::NonFinite { at, .. }
            | Error::DuplicateName { at, .. } => *at = Some(Position { line, column }),
            _ => {}
        }
        e
    }
}

/// Byte offset → line and column.
struct Lines<'a> {
    text: &'a str,
    starts: Vec<usize>,
}

impl<'a> Lines<'a> {
    fn new(text: &'a str) -> Self {
        let mut starts = vec![0];
        starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        Lines { text, starts }
    }
    fn pos(&self, offset: usize) -> Pos {
        let offset = offset.min(self.text.len());
        let line = self.starts.partition_point(|&s| s <= offset).max(1);
        let start = self.starts[line - 1];
        let column = self
            .text
            .get(start..offset)
            .map_or(offset - start, |s| s.chars().count())
            + 1;
        (line, column)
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
/// Joint types that need an `<axis>` (urdf-rs silently uses x without one).
const AXIS_TYPES: [&str; 4] = ["revolute", "continuous", "prismatic", "planar"];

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
        // Infinite limits mean "no limit" (urdf-rs itself writes them for URDF 1.2).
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

/// Parses a whitespace-separated list of exactly `n` numbers.
fn parse_numbers(text: &str, n: usize, allow_inf: bool) -> std::result::Result<Vec<f64>, String> {
    let mut out = Vec::with_capacity(n);
    for token in text.split_whitespace() {
        let v: f64 = token
            .parse()
            .map_err(|_| format!("has '{token}', which is not a number"))?;
        if v.is_nan() || (!allow_inf && v.is_infinite()) {
            return Err(format!("has '{token}', which is not finite"));
        }
        if v.is_finite() && v.abs() > MAX_MAGNITUDE {
            // Finite but absurd: m·c² and the algorithms' products would overflow.
            return Err(format!(
                "has '{token}', larger in magnitude than {MAX_MAGNITUDE:e}"
            ));
        }
        out.push(v);
    }
    if out.len() != n {
        return Err(format!(
            "has {} number{}, expected {n}",
            out.len(),
            if out.len() == 1 { "" } else { "s" }
        ));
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
    Link(String),
    Joint {
        name: String,
        kind: String,
        axis: bool,
    },
}

impl Owner {
    fn describe(&self) -> String {
        match self {
            Owner::None => "robot".to_string(),
            Owner::Link(n) => format!("link '{n}'"),
            Owner::Joint { name, .. } => format!("joint '{name}'"),
        }
    }
}

fn attributes(e: &BytesStart<'_>, at: Pos) -> Result<Vec<(String, String)>> {
    let xml_err = |message: String| Error::Xml {
        message,
        line: Some(at.0),
        column: Some(at.1),
    };
    let mut out = Vec::new();
    for a in e.attributes() {
        let a = a.map_err(|err| xml_err(err.to_string()))?;
        let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
        let value = a
            .unescape_value()
            .map_err(|err| xml_err(format!("attribute {key}: {err}")))?
            .into_owned();
        out.push((key, value));
    }
    Ok(out)
}

fn get<'v>(attrs: &'v [(String, String)], key: &str) -> Option<&'v str> {
    attrs
        .iter()
        .find(|(k, _)| k == key)
        .map(|(_, v)| v.as_str())
}

/// Runs the pre-pass over `xml`.
pub(super) fn scan(xml: &str) -> Result<Scan> {
    if xml.len() > MAX_URDF_BYTES {
        return Err(Error::TooLarge {
            what: format!("{} bytes, above the {MAX_URDF_BYTES} byte bound", xml.len()),
        });
    }
    let lines = Lines::new(xml);
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut out = Scan::default();
    let mut stack: Vec<Open> = Vec::new();
    let mut owner = Owner::None;
    let mut seen_root = false;
    let mut elements = 0usize;
    // (joint, role, link, place) for the check once every link is known.
    let mut link_refs: Vec<(String, &'static str, String, Pos)> = Vec::new();
    loop {
        let offset = usize::try_from(reader.buffer_position()).unwrap_or(usize::MAX);
        let event = reader.read_event().map_err(|e| {
            let (line, column) =
                lines.pos(usize::try_from(reader.error_position()).unwrap_or(usize::MAX));
            Error::Xml {
                message: e.to_string(),
                line: Some(line),
                column: Some(column),
            }
        })?;
        let at = lines.pos(offset);
        match event {
            Event::Start(_) | Event::Empty(_) => {
                let (e, empty) = match &event {
                    Event::Start(e) => (e, false),
                    Event::Empty(e) => (e, true),
                    _ => continue,
                };
                elements += 1;
                if elements > MAX_XML_ELEMENTS {
                    return Err(Error::TooLarge {
                        what: format!(
                            "more than {MAX_XML_ELEMENTS} elements (line {}, column {})",
                            at.0, at.1
                        ),
                    });
                }
                if stack.len() >= MAX_XML_DEPTH {
                    return Err(Error::TooLarge {
                        what: format!(
                            "elements nested deeper than {MAX_XML_DEPTH} levels (line {}, column {})",
                            at.0, at.1
                        ),
                    });
                }
                let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                let attrs = attributes(e, at)?;
                open(
                    &mut out,
                    &mut stack,
                    &mut owner,
                    &mut seen_root,
                    &mut link_refs,
                    &name,
                    &attrs,
                    at,
                )?;
                stack.push(Open {
                    name,
                    at,
                    seen: HashSet::new(),
                });
                if empty {
                    close(&mut stack, &mut owner)?;
                }
            }
            Event::End(_) => close(&mut stack, &mut owner)?,
            Event::DocType(_) => {
                return Err(Error::Xml {
                    message: "document type declarations (<!DOCTYPE …>) are not accepted in a URDF"
                        .into(),
                    line: Some(at.0),
                    column: Some(at.1),
                })
            }
            Event::Text(t) if stack.is_empty() && !t.iter().all(|b| b.is_ascii_whitespace()) => {
                return Err(Error::Xml {
                    message: "text outside the root element".into(),
                    line: Some(at.0),
                    column: Some(at.1),
                });
            }
            Event::CData(_) | Event::GeneralRef(_) if stack.is_empty() => {
                return Err(Error::Xml {
                    message: "text outside the root element".into(),
                    line: Some(at.0),
                    column: Some(at.1),
                })
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if let Some(open) = stack.last() {
        return Err(Error::Xml {
            message: format!("element <{}> is never closed", open.name),
            line: None,
            column: None,
        });
    }
    if !seen_root {
        return Err(Error::Xml {
            message: "no root element (empty document)".into(),
            line: None,
            column: None,
        });
    }
    for (joint, role, link, (line, column)) in link_refs {
        if !out.links.contains_key(&link) {
            return Err(Error::UnknownLink {
                joint,
                role,
                link,
                at: Some(Position { line, column }),
            });
        }
    }
    Ok(out)
}

#[allow(clippy::too_many_arguments)]
fn open(
    out: &mut Scan,
    stack: &mut [Open],
    owner: &mut Owner,
    seen_root: &mut bool,
    link_refs: &mut Vec<(String, &'static str, String, Pos)>,
    name: &str,
    attrs: &[(String, String)],
    at: Pos,
) -> Result<()> {
    let (line, column) = at;
    if stack.is_empty() {
        if *seen_root {
            return Err(Error::Xml {
                message: format!("a second root element <{name}>"),
                line: Some(line),
                column: Some(column),
            });
        }
        *seen_root = true;
        if name != "robot" {
            return Err(Error::UnknownRoot {
                found: name.to_string(),
                line,
                column,
            });
        }
        return Ok(());
    }
    let single = {
        let parent_path: Vec<&str> = stack.iter().map(|o| o.name.as_str()).collect();
        single_children(&parent_path)
            .iter()
            .copied()
            .find(|&c| c == name)
    };
    // At most one of some children.
    let path_len = stack.len();
    if let (Some(parent), Some(single)) = (stack.last_mut(), single) {
        {
            if !parent.seen.insert(single) {
                let element = if path_len == 2 {
                    owner.describe()
                } else {
                    format!("<{}> of {}", parent.name, owner.describe())
                };
                return Err(Error::DuplicateElement {
                    element,
                    child: name.to_string(),
                    line,
                    column,
                });
            }
        }
    }
    let mut path: Vec<&str> = stack.iter().map(|o| o.name.as_str()).collect();
    path.push(name);
    let required = |attribute: &'static str, element: String| -> Result<String> {
        match get(attrs, attribute) {
            Some(v) if !v.trim().is_empty() => Ok(v.to_string()),
            _ => Err(Error::MissingAttribute {
                element,
                attribute,
                line,
                column,
            }),
        }
    };
    match path.as_slice() {
        ["robot", "link"] => {
            let n = required("name", "<link>".into())?;
            if out.links.contains_key(&n) {
                return Err(Error::DuplicateName {
                    kind: NameKind::Link,
                    name: n,
                    at: Some(Position { line, column }),
                });
            }
            out.links.insert(n.clone(), LinkPos { at, inertial: None });
            *owner = Owner::Link(n);
        }
        ["robot", "joint"] => {
            let n = required("name", "<joint>".into())?;
            let kind = required("type", format!("joint '{n}'"))?;
            if out.joints.contains_key(&n) {
                return Err(Error::DuplicateName {
                    kind: NameKind::Joint,
                    name: n,
                    at: Some(Position { line, column }),
                });
            }
            if !JOINT_TYPES.contains(&kind.as_str()) {
                return Err(Error::Unsupported {
                    joint: n,
                    kind,
                    at: Some(Position { line, column }),
                });
            }
            out.joints.insert(
                n.clone(),
                JointPos {
                    at,
                    ..JointPos::default()
                },
            );
            *owner = Owner::Joint {
                name: n,
                kind,
                axis: false,
            };
        }
        ["robot", "link", "inertial"] => {
            if let Owner::Link(n) = owner {
                if let Some(l) = out.links.get_mut(n.as_str()) {
                    l.inertial = Some(at);
                }
            }
        }
        ["robot", "link", "inertial", "mass"] => {
            required("value", format!("<mass> of {}", owner.describe()))?;
        }
        ["robot", "link", "inertial", "inertia"] => {
            for a in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"] {
                required(a, format!("<inertia> of {}", owner.describe()))?;
            }
        }
        ["robot", "joint", role @ ("parent" | "child")] => {
            let role: &'static str = if *role == "parent" { "parent" } else { "child" };
            let link = required("link", format!("<{role}> of {}", owner.describe()))?;
            if let Owner::Joint { name, .. } = owner {
                link_refs.push((name.clone(), role, link, at));
            }
        }
        ["robot", "joint", "axis"] => {
            required("xyz", format!("<axis> of {}", owner.describe()))?;
            if let Owner::Joint { name, axis, .. } = owner {
                *axis = true;
                if let Some(j) = out.joints.get_mut(name.as_str()) {
                    j.axis = Some(at);
                }
            }
        }
        ["robot", "joint", part @ ("origin" | "limit")] => {
            if let Owner::Joint { name, .. } = owner {
                if let Some(j) = out.joints.get_mut(name.as_str()) {
                    if *part == "origin" {
                        j.origin = Some(at);
                    } else {
                        j.limit = Some(at);
                    }
                }
            }
        }
        ["robot", "joint", "mimic"] => {
            required("joint", format!("<mimic> of {}", owner.describe()))?;
        }
        // Geometry is never used for dynamics, but urdf-rs fails on it without a place.
        ["robot", "link", "visual" | "collision", "geometry", shape] => {
            let needed: &[&'static str] = match *shape {
                "box" => &["size"],
                "cylinder" | "capsule" => &["radius", "length"],
                "sphere" => &["radius"],
                "mesh" => &["filename"],
                _ => &[],
            };
            for &attribute in needed {
                required(attribute, format!("<{shape}> of {}", owner.describe()))?;
            }
        }
        _ => {}
    }
    let mut values: HashMap<&str, f64> = HashMap::new();
    for &(attribute, n, allow_inf) in numeric_attributes(&path) {
        if let Some(text) = get(attrs, attribute) {
            let v = parse_numbers(text, n, allow_inf).map_err(|reason| Error::BadNumber {
                element: format!("<{name}> of {}", owner.describe()),
                attribute: attribute.to_string(),
                text: text.to_string(),
                reason,
                line,
                column,
            })?;
            if n == 1 {
                values.insert(attribute, v[0]);
            }
        }
    }
    if let (["robot", "joint", "limit"], Some(&lower), Some(&upper), Owner::Joint { name, .. }) = (
        path.as_slice(),
        values.get("lower"),
        values.get("upper"),
        &*owner,
    ) {
        if lower > upper {
            return Err(Error::BadLimits {
                joint: name.clone(),
                lower,
                upper,
                at: Some(Position { line, column }),
            });
        }
    }
    Ok(())
}

fn close(stack: &mut Vec<Open>, owner: &mut Owner) -> Result<()> {
    let Some(open) = stack.pop() else {
        return Ok(());
    };
    let (line, column) = open.at;
    let is = |names: &[&str]| {
        stack.len() + 1 == names.len()
            && stack.iter().zip(names).all(|(o, n)| o.name == *n)
            && open.name == names[names.len() - 1]
    };
    if is(&["robot", "link", "inertial"]) {
        // urdf-rs needs both and would fail without saying where.
        for missing in ["mass", "inertia"] {
            if !open.seen.contains(missing) {
                return Err(Error::MissingElement {
                    element: format!("<inertial> of {}", owner.describe()),
                    missing,
                    line,
                    column,
                });
            }
        }
    } else if is(&["robot", "joint"]) {
        if let Owner::Joint {
            name, kind, axis, ..
        } = &*owner
        {
            for missing in ["parent", "child"] {
                if !open.seen.contains(missing) {
                    return Err(Error::MissingElement {
                        element: format!("joint '{name}'"),
                        missing,
                        line,
                        column,
                    });
                }
            }
            if !*axis && AXIS_TYPES.contains(&kind.as_str()) {
                return Err(Error::MissingAxis {
                    joint: name.clone(),
                    kind: kind.clone(),
                    at: Some(Position { line, column }),
                });
            }
        }
        *owner = Owner::None;
    } else if is(&["robot", "link", "visual"]) || is(&["robot", "link", "collision"]) {
        if !open.seen.contains("geometry") {
            return Err(Error::MissingElement {
                element: format!("<{}> of {}", open.name, owner.describe()),
                missing: "geometry",
                line,
                column,
            });
        }
    } else if is(&["robot", "link"]) {
        *owner = Owner::None;
    }
    Ok(())
}
