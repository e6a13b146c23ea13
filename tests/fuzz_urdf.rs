//! Mutation fuzzing of the URDF loader inside `cargo test`: valid URDFs are mutated (numbers
//! replaced by hostile text, bytes deleted or duplicated, markup inserted, elements dropped,
//! names swapped) and the loader must never panic: it returns either a model on which the
//! algorithms run with finite results, or a named error.
//!
//! Cases: 20,000 by default; set `GAIT_DYN_FUZZ_CASES` for more (or fewer). Coverage-guided
//! fuzzing of the same loader: `fuzz/` (docs/fuzzing.md).

mod common;

use common::{mutate, Rng};
use gait_dyn::algorithms::{aba, crba, rnea};
use gait_dyn::error::Error;
use gait_dyn::io::LoadError;
use gait_dyn::model::Model;
use proptest::prelude::*;

/// A multi-line model with every URDF feature the loader reads or skips: fixed children with
/// mass, a prismatic joint, a continuous joint, visuals with `package://` meshes, materials,
/// limits, dynamics, a gazebo block.
const FEATURES: &str = r#"<?xml version="1.0"?>
<robot name="features">
  <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
  <link name="base"/>
  <joint name="hip" type="revolute">
    <parent link="base"/>
    <child link="thigh"/>
    <origin xyz="0 0.1 1.0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="100" velocity="10"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="thigh">
    <inertial>
      <origin xyz="0 0 -0.2" rpy="0.1 0 0"/>
      <mass value="8"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.02"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <geometry><mesh filename="package://gait/meshes/thigh.stl" scale="1 1 1"/></geometry>
      <material name="grey"/>
    </visual>
    <collision><geometry><cylinder radius="0.05" length="0.4"/></geometry></collision>
  </link>
  <joint name="knee" type="continuous">
    <parent link="thigh"/>
    <child link="shank"/>
    <origin xyz="0 0 -0.4" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="shank">
    <inertial>
      <origin xyz="0 0 -0.2"/>
      <mass value="3"/>
      <inertia ixx="0.04" ixy="0.001" ixz="0" iyy="0.04" iyz="0" izz="0.006"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.4"/></geometry></visual>
  </link>
  <joint name="foot_fixed" type="fixed">
    <parent link="shank"/>
    <child link="foot"/>
    <origin xyz="0 0 -0.4" rpy="0 0 0"/>
  </joint>
  <link name="foot">
    <inertial>
      <mass value="1"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.004"/>
    </inertial>
    <visual><geometry><sphere radius="0.05"/></geometry></visual>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="base"/>
    <child link="crutch"/>
    <origin xyz="0.3 -0.2 0.8" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5" upper="0.5" effort="100" velocity="1"/>
  </joint>
  <link name="crutch">
    <inertial>
      <mass value="0.8"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <gazebo reference="thigh"><mu1>0.9</mu1></gazebo>
</robot>
"#;

/// Text a mutated number may become.
const HOSTILE_NUMBERS: &[&str] = &[
    "nan",
    "NaN",
    "inf",
    "-inf",
    "infinity",
    "-1",
    "-0",
    "0",
    "1e309",
    "-1e309",
    "1e-320",
    "abc",
    "",
    " ",
    "1 2",
    "1 2 3 4",
    "1,5",
    "0x10",
    "+",
    "1e",
    "--1",
    "1e308",
    "3.4028235e38",
    "1 abc 2",
];

/// Markup a mutation may insert.
const SNIPPETS: &[&str] = &[
    "<",
    ">",
    "/>",
    "</link>",
    "</joint>",
    "</robot>",
    "<robot name=\"x\">",
    "<link name=\"base\"/>",
    "<link name=\"extra\"/>",
    "<joint name=\"hip\" type=\"fixed\"><parent link=\"base\"/><child link=\"extra\"/></joint>",
    "<joint name=\"j\" type=\"revolute\"><parent link=\"foot\"/><child link=\"base\"/><axis xyz=\"0 0 1\"/></joint>",
    "<axis xyz=\"0 0 0\"/>",
    "<axis xyz=\"1 0 0\"/>",
    "<origin xyz=\"1 2 3\"/>",
    "<limit lower=\"1\" upper=\"-1\" effort=\"1\" velocity=\"1\"/>",
    "<mimic joint=\"hip\" multiplier=\"2\"/>",
    "<inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial>",
    "<mesh filename=\"package://nowhere/x.stl\"/>",
    "&amp;",
    "&bogus;",
    "&#0;",
    "&#x110000;",
    "\"",
    "'",
    "=",
    "<!--",
    "-->",
    "<![CDATA[",
    "]]>",
    "<?xml version=\"1.0\"?>",
    "<!DOCTYPE robot>",
    "\u{0}",
    "é",
    "\u{FEFF}",
    "type=\"floating\"",
    "type=\"planar\"",
    "name=\"\"",
];

/// One random mutation of `s`, driven by `r`.
fn mutate(s: &str, op: u8, r: &mut Rng) -> String {
    let b = s.as_bytes();
    let mut out: Vec<u8>;
    if op % 10 >= 8 {
        return spell(s, r.below(3), r).unwrap_or_else(|| s.to_string());
    }
    match op % 8 {
        0 | 1 => match mutate::replace_number(b, HOSTILE_NUMBERS, r) {
            Some(v) => out = v,
            None => return s.to_string(),
        },
        2 => out = mutate::delete_range(b, 64, r),
        3 => out = mutate::duplicate_range(b, 200, r),
        4 => out = mutate::insert_snippet(b, SNIPPETS, r),
        5 => {
            // Drop a whole element `<…/>` or `<x …>…</x>` (missing axis, parent, mass, …).
            let opens: Vec<usize> = (0..b.len())
                .filter(|&i| b[i] == b'<' && b.get(i + 1).is_some_and(|c| c.is_ascii_alphabetic()))
                .collect();
            if opens.is_empty() {
                return s.to_string();
            }
            let i = opens[r.below(opens.len())];
            let name_end = (i + 1..b.len())
                .find(|&k| !(b[k].is_ascii_alphanumeric() || b[k] == b'_'))
                .unwrap_or(b.len());
            let name = &s[i + 1..name_end];
            let tag_end = s[i..].find('>').map_or(b.len(), |k| i + k + 1);
            let end = if b[..tag_end].ends_with(b"/>") {
                tag_end
            } else {
                let close = format!("</{name}>");
                s[i..].find(&close).map_or(tag_end, |k| i + k + close.len())
            };
            out = b[..i].to_vec();
            out.extend_from_slice(&b[end..]);
        }
        6 => {
            // Give an attribute value another attribute's value (swaps names, link refs, types).
            let values: Vec<(usize, usize)> = s
                .match_indices("=\"")
                .filter_map(|(k, _)| {
                    let start = k + 2;
                    s[start..].find('"').map(|len| (start, start + len))
                })
                .collect();
            if values.len() < 2 {
                return s.to_string();
            }
            let (a0, a1) = values[r.below(values.len())];
            let (c0, c1) = values[r.below(values.len())];
            out = b[..a0].to_vec();
            out.extend_from_slice(&b[c0..c1]);
            out.extend_from_slice(&b[a1..]);
        }
        _ => out = mutate::overwrite_byte(b, b"<>/=\"' \n\t&;!?-0123456789.eabcxyz", r),
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// Elements the loader reads (not `<gazebo>` and other extensions, which it skips unread).
const KNOWN_ELEMENTS: &[&str] = &[
    "link",
    "joint",
    "inertial",
    "origin",
    "mass",
    "inertia",
    "parent",
    "child",
    "axis",
    "limit",
    "dynamics",
    "visual",
    "collision",
    "geometry",
    "box",
    "sphere",
    "cylinder",
    "mesh",
    "material",
    "color",
];

/// Attributes of those elements.
const KNOWN_ATTRIBUTES: &[&str] = &[
    "name", "type", "link", "xyz", "rpy", "value", "ixx", "ixy", "ixz", "iyy", "iyz", "izz",
    "lower", "upper", "effort", "velocity", "damping", "friction", "filename", "scale", "size",
    "radius", "length", "rgba",
];

/// A spelling that readers matching local names (urdf-rs) read but the loader's checks would
/// not see (issue 10, part A), applied at a random place of `s` that the loader reads:
/// `kind` 0 prefixes an element (`<x:origin …>`, its end tag too), 1 an attribute
/// (`x:xyz="…"`), 2 moves an attribute into a child element (`<origin><xyz>…</xyz></origin>`).
/// The namespace is declared on `<robot>`. `None` when `s` has no such place.
fn spell(s: &str, kind: usize, r: &mut Rng) -> Option<String> {
    let declare = |t: String| t.replacen("<robot ", "<robot xmlns:x=\"urn:x\" ", 1);
    match kind {
        0 => {
            let mut opens: Vec<(usize, &str)> = Vec::new();
            for name in KNOWN_ELEMENTS {
                let tag = format!("<{name}");
                for (i, m) in s.match_indices(&tag) {
                    if s[i + m.len()..].starts_with([' ', '>', '/']) {
                        opens.push((i, name));
                    }
                }
            }
            if opens.is_empty() {
                return None;
            }
            let (i, name) = opens[r.below(opens.len())];
            let tag_end = i + s[i..].find('>')? + 1;
            let mut out = format!("{}<x:{}", &s[..i], &s[i + 1..tag_end]);
            let rest = &s[tag_end..];
            if s[..tag_end].ends_with("/>") {
                out.push_str(rest);
            } else {
                // The matching end tag: the first one at depth 0 (these elements do not nest).
                let close = format!("</{name}>");
                let k = rest.find(&close)?;
                out.push_str(&rest[..k]);
                out.push_str(&format!("</x:{name}>"));
                out.push_str(&rest[k + close.len()..]);
            }
            Some(declare(out))
        }
        1 => {
            let attrs = known_attribute_places(s);
            if attrs.is_empty() {
                return None;
            }
            let (i, _, _) = attrs[r.below(attrs.len())];
            Some(declare(format!("{}x:{}", &s[..i], &s[i..])))
        }
        _ => {
            // An attribute of a self-closing element becomes a child element.
            let attrs: Vec<(usize, usize, usize)> = known_attribute_places(s)
                .into_iter()
                .filter(|&(i, _, _)| {
                    let start = s[..i].rfind('<').unwrap_or(0);
                    s[i..]
                        .find('>')
                        .is_some_and(|k| s[..i + k + 1].ends_with("/>"))
                        && !s[start..i].contains('>')
                })
                .collect();
            if attrs.is_empty() {
                return None;
            }
            let (i, eq, end) = attrs[r.below(attrs.len())];
            let (key, value) = (&s[i..eq], &s[eq + 2..end - 1]);
            // The element's end after the value (a swapped value may itself contain "/>").
            let close = end + s[end..].find("/>")?;
            let start = s[..i].rfind('<')?;
            let name_end = start + 1 + s[start + 1..].find([' ', '/', '>'])?;
            let element = &s[start + 1..name_end];
            Some(format!(
                "{}{}><{key}>{value}</{key}></{element}>{}",
                &s[..i],
                &s[end..close],
                &s[close + 2..]
            ))
        }
    }
}

/// Places `(start, '=' index, end after the closing quote)` of the known attributes of `s`
/// (outside `<gazebo>`, which the bases use only with its own attribute `reference`).
fn known_attribute_places(s: &str) -> Vec<(usize, usize, usize)> {
    let mut out = Vec::new();
    for name in KNOWN_ATTRIBUTES {
        for (k, m) in s.match_indices(&format!(" {name}=\"")) {
            let i = k + 1;
            let eq = i + name.len();
            if let Some(len) = s[k + m.len()..].find('"') {
                let before = &s[..i];
                let in_gazebo = before
                    .rfind("<gazebo")
                    .is_some_and(|g| before[g..].find("</gazebo>").is_none());
                if !in_gazebo && !before.ends_with("robot ") {
                    out.push((i, eq, k + m.len() + len + 1));
                }
            }
        }
    }
    out.sort_unstable();
    out
}

/// The loader's contract on any text: a model the algorithms accept, or a named error.
/// (cargo-fuzz found that a lone link is a valid model with no degree of freedom.)
fn check(xml: &str) -> std::result::Result<(), String> {
    match Model::from_urdf_str(xml) {
        Ok(m) => {
            let nv = m.nv();
            if m.joint_names().len() != nv {
                return Err(format!(
                    "model with nv = {nv} but {} joint names",
                    m.joint_names().len()
                ));
            }
            // A model may have no moving joint (a single link); one that moves carries mass.
            let mass = m.total_mass();
            if !(mass.is_finite() && mass >= 0.0 && (nv == 0 || mass > 0.0)) {
                return Err(format!("total mass {mass} with nv = {nv}"));
            }
            let mut d = m.data();
            let q = vec![0.3; nv];
            let v = vec![-0.2; nv];
            let tau = rnea(&m, &mut d, &q, &v, &v)
                .map_err(|e| format!("rnea failed on a loaded model: {e}"))?;
            if tau.iter().any(|x| !x.is_finite()) {
                return Err("rnea gave non-finite torques".into());
            }
            let mm = crba(&m, &mut d, &q).map_err(|e| format!("crba failed: {e}"))?;
            if mm.iter().any(|x| !x.is_finite()) {
                return Err("crba gave a non-finite mass matrix".into());
            }
            match aba(&m, &mut d, &q, &v, &v) {
                Ok(a) if a.iter().all(|x| x.is_finite()) => Ok(()),
                Ok(_) => Err("aba gave non-finite accelerations".into()),
                // A mutation can make a motion that moves no mass: named, not noise.
                Err(Error::SingularInertia { .. } | Error::NonFiniteResult { .. }) => Ok(()),
                Err(e) => Err(format!("aba failed: {e}")),
            }
        }
        Err(e) => {
            let text = e.to_string();
            if text.trim().is_empty() {
                Err(format!("error without a message: {e:?}"))
            } else {
                Ok(())
            }
        }
    }
}

fn bases() -> Vec<String> {
    let mut v = vec![FEATURES.to_string()];
    for (seed, n) in [(1u64, 3usize), (2, 6), (3, 10)] {
        v.push(common::random_tree_urdf(&mut Rng::new(seed), n));
    }
    v
}

fn cases() -> u32 {
    std::env::var("GAIT_DYN_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(20_000)
}

#[test]
fn every_base_model_is_valid() {
    for b in bases() {
        Model::from_urdf_str(&b).expect("base URDF must load");
        check(&b).expect("base URDF must pass the checks");
    }
}

/// The mutations reach both outcomes (otherwise the fuzzing below would prove little).
#[test]
fn mutations_reach_models_and_errors() {
    let bases = bases();
    let (mut ok, mut located, mut err) = (0, 0, 0);
    let mut r = Rng::new(7);
    for i in 0..2_000u64 {
        let xml = mutate(&bases[(i % 4) as usize], (i % 8) as u8, &mut r);
        match Model::from_urdf_str(&xml) {
            Ok(_) => ok += 1,
            Err(e) => {
                err += 1;
                if e.location().is_some() {
                    located += 1;
                }
            }
        }
    }
    assert!(ok > 100 && err > 100, "ok {ok}, err {err}");
    // Most rejections say where.
    assert!(located * 2 > err, "located {located} of {err}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_urdf_never_panics(
        base in 0usize..4,
        ops in prop::collection::vec((any::<u8>(), any::<u64>()), 1..5),
    ) {
        let bases = bases_cached();
        let mut xml = bases[base].clone();
        for (op, seed) in ops {
            xml = mutate(&xml, op, &mut Rng::new(seed));
        }
        if let Err(why) = check(&xml) {
            prop_assert!(false, "{why}\n--- input ---\n{xml}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases() / 10, failure_persistence: None, ..ProptestConfig::default() })]

    /// Every spelling of part A, anywhere the loader reads, in every base: refused, located,
    /// on one line (a prefixed name or a child element as `LoadError::Spelling`; moving a
    /// required attribute out may be refused first as missing).
    #[test]
    fn spelling_mutants_are_refused(base in 0usize..4, kind in 0usize..3, seed in any::<u64>()) {
        let bases = bases_cached();
        let Some(xml) = spell(&bases[base], kind, &mut Rng::new(seed)) else {
            return Ok(());
        };
        match Model::from_urdf_str(&xml) {
            Ok(_) => prop_assert!(false, "accepted a spelling the checks do not read:\n{xml}"),
            Err(e) => {
                let text = e.to_string();
                prop_assert!(e.location().is_some() && !text.contains('\n'), "{text}");
                let spelling = matches!(e, LoadError::Spelling { .. });
                let missing = matches!(e, LoadError::MissingAttribute { .. });
                prop_assert!(spelling || (kind == 2 && missing), "{text}\n{xml}");
            }
        }
    }
}

/// Each spelling kind reaches every base (the property above would prove little otherwise).
#[test]
fn spellings_apply_to_every_base() {
    for (b, base) in bases().iter().enumerate() {
        for kind in 0..3 {
            let hits = (0..50u64)
                .filter(|&s| spell(base, kind, &mut Rng::new(s)).is_some())
                .count();
            assert!(hits > 0, "kind {kind} never applies to base {b}");
        }
    }
}

fn bases_cached() -> &'static [String] {
    static BASES: std::sync::OnceLock<Vec<String>> = std::sync::OnceLock::new();
    BASES.get_or_init(bases)
}
