//! The animation channels of a glTF document, checked once at the boundary.

use serde_json::Value;
use serde_json::value::RawValue;

use crate::error::ErrorKind;
use crate::gltf::document::Document;
use crate::gltf::json;
use crate::math::track::Interpolation;

/// What a channel animates.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Target {
    /// `translation` of a node (also `KHR_animation_pointer` to `/nodes/N/translation`).
    Translation,
    /// `rotation`.
    Rotation,
    /// `scale`.
    Scale,
    /// Morph target `weights`.
    Weights,
    /// Any other `KHR_animation_pointer` target, with its pointer.
    Pointer(String),
    /// A path this tool does not know.
    Other(String),
}

impl Target {
    /// The name used in reports (`translation`, `rotation`, …, or the pointer).
    pub fn name(&self) -> &str {
        match self {
            Target::Pointer(p) | Target::Other(p) => p,
            known => known.known_name().unwrap_or_default(),
        }
    }

    /// The name of a node property glTF defines (`translation`, `rotation`, `scale`,
    /// `weights`); `None` for a pointer or another path.
    pub fn known_name(&self) -> Option<&'static str> {
        match self {
            Target::Translation => Some("translation"),
            Target::Rotation => Some("rotation"),
            Target::Scale => Some("scale"),
            Target::Weights => Some("weights"),
            Target::Pointer(_) | Target::Other(_) => None,
        }
    }
}

/// One animation channel with its sampler, resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct ChannelInfo {
    /// Animation index.
    pub animation: usize,
    /// Animation name, if any.
    pub animation_name: Option<String>,
    /// Channel index within the animation.
    pub channel: usize,
    /// Sampler index within the animation.
    pub sampler: usize,
    /// Target node, if the channel names one.
    pub node: Option<usize>,
    /// Target node's name, if any.
    pub node_name: Option<String>,
    /// What is animated.
    pub target: Target,
    /// Sampler interpolation.
    pub interpolation: Interpolation,
    /// Input (time) accessor.
    pub input: usize,
    /// Output accessor.
    pub output: usize,
}

impl ChannelInfo {
    /// `animation 0 ("Walk") channel 2`, for messages.
    pub fn place(&self) -> String {
        format!(
            "{} channel {}",
            animation_place(self.animation, self.animation_name.as_deref()),
            self.channel
        )
    }
}

pub(crate) fn animation_place(index: usize, name: Option<&str>) -> String {
    match name {
        Some(n) => format!("animation {index} ({n:?})"),
        None => format!("animation {index}"),
    }
}

/// Every channel of every animation, with its references checked: sampler, node and accessor
/// indices exist, the interpolation is known, and output counts fit the input count.
///
/// # Errors
///
/// [`ErrorKind::Animation`] naming the animation, channel or sampler at fault.
pub(crate) fn channels(doc: &Document) -> Result<Vec<ChannelInfo>, ErrorKind> {
    let mut out = Vec::new();
    for a in 0..doc.len("animations") {
        let text = doc.element_text("animations", a).unwrap_or_default();
        // Each channel and sampler is parsed alone: an animation of many is never one tree.
        let lists = serde_json::from_str::<Lists<'_>>(&text).ok();
        let name = lists
            .as_ref()
            .and_then(|l| l.name.as_ref())
            .and_then(Value::as_str)
            .map(str::to_string);
        let here = animation_place(a, name.as_deref());
        let Some(lists) = lists else {
            return Err(ErrorKind::Animation {
                place: here,
                problem: "is not an object".into(),
            });
        };
        let samplers = elements(lists.samplers);
        for (c, ch) in elements(lists.channels).into_iter().enumerate() {
            let ch: Value = serde_json::from_str(ch.get()).unwrap_or(Value::Null);
            let place = format!("{here} channel {c}");
            let fail = |problem: String| ErrorKind::Animation {
                place: place.clone(),
                problem,
            };
            let s = json::index_field(&ch, "sampler")
                .ok_or_else(|| fail("has no valid sampler index".into()))?;
            let sampler = samplers
                .get(s)
                .and_then(|raw| serde_json::from_str::<Value>(raw.get()).ok())
                .filter(Value::is_object)
                .ok_or_else(|| {
                    fail(format!(
                        "sampler {s} does not exist ({} samplers)",
                        samplers.len()
                    ))
                })?;
            let (target, node) = target(doc, &ch).map_err(fail)?;
            let (interpolation, input, output) =
                sampler_of(doc, &sampler, &target).map_err(|problem| ErrorKind::Animation {
                    place: format!("{here} sampler {s}"),
                    problem,
                })?;
            out.push(ChannelInfo {
                animation: a,
                animation_name: name.clone(),
                channel: c,
                sampler: s,
                node,
                node_name: node.and_then(|n| doc.name("nodes", n)),
                target,
                interpolation,
                input,
                output,
            });
        }
    }
    Ok(out)
}

/// The members of an animation [`channels`] reads, the lists as their text.
#[derive(serde::Deserialize)]
struct Lists<'a> {
    name: Option<Value>,
    #[serde(borrow)]
    channels: Option<&'a RawValue>,
    #[serde(borrow)]
    samplers: Option<&'a RawValue>,
}

/// The elements of a list's text, none when it is absent or not an array.
fn elements(list: Option<&RawValue>) -> Vec<&RawValue> {
    list.and_then(|l| serde_json::from_str(l.get()).ok())
        .unwrap_or_default()
}

/// What channel `ch` animates, and its node.
fn target(doc: &Document, ch: &Value) -> Result<(Target, Option<usize>), String> {
    let nodes = doc.len("nodes");
    let target = ch
        .get("target")
        .filter(|t| t.is_object())
        .ok_or("has no target")?;
    let node = match target.get("node") {
        None => None,
        Some(v) => {
            let n = v
                .as_u64()
                .map(|n| n as usize)
                .ok_or("target.node is not an index")?;
            if n >= nodes {
                return Err(format!("target node {n} does not exist ({nodes} nodes)"));
            }
            Some(n)
        }
    };
    let path = target
        .get("path")
        .and_then(Value::as_str)
        .ok_or("target.path is missing")?;
    Ok(match path {
        "translation" => (Target::Translation, node),
        "rotation" => (Target::Rotation, node),
        "scale" => (Target::Scale, node),
        "weights" => (Target::Weights, node),
        "pointer" => pointer_target(target, nodes)?,
        other => (Target::Other(other.to_string()), node),
    })
}

/// A channel's `sampler` (for a channel that animates `target`): its interpolation and input and
/// output accessors, which must exist and whose counts must fit each other.
fn sampler_of(
    doc: &Document,
    sampler: &Value,
    target: &Target,
) -> Result<(Interpolation, usize, usize), String> {
    let accessors = doc.len("accessors");
    let interpolation = match sampler.get("interpolation") {
        None => Interpolation::Linear,
        Some(v) => v
            .as_str()
            .and_then(Interpolation::from_gltf)
            .ok_or_else(|| format!("unknown interpolation {v}"))?,
    };
    let mut io = [0usize; 2];
    for (slot, key) in io.iter_mut().zip(["input", "output"]) {
        let i = json::index_field(sampler, key)
            .ok_or_else(|| format!("has no valid {key} accessor"))?;
        if i >= accessors {
            return Err(format!(
                "{key} accessor {i} does not exist ({accessors} accessors)"
            ));
        }
        *slot = i;
    }
    let [input, output] = io;
    #[derive(serde::Deserialize)]
    struct Count {
        count: Option<u64>,
    }
    let count_of = |i: usize| doc.item_as::<Count>("accessors", i).and_then(|a| a.count);
    if let (Some(ni), Some(no)) = (count_of(input), count_of(output)) {
        let per = if interpolation == Interpolation::CubicSpline {
            3
        } else {
            1
        };
        let ok = match target {
            Target::Weights | Target::Pointer(_) | Target::Other(_) => no % (ni * per).max(1) == 0,
            _ => no == ni * per,
        };
        if !ok {
            return Err(format!(
                "{} output accessor {output} has {no} elements for {ni} keys (expected {})",
                interpolation.as_gltf(),
                if per == 3 {
                    "three per key"
                } else {
                    "one per key"
                }
            ));
        }
    }
    Ok((interpolation, input, output))
}

/// A `KHR_animation_pointer` target: `/nodes/N/translation` is a translation channel of node N;
/// any other pointer is passed through.
fn pointer_target(target: &Value, nodes: usize) -> Result<(Target, Option<usize>), String> {
    let pointer = target
        .get("extensions")
        .and_then(|e| e.get("KHR_animation_pointer"))
        .and_then(|p| p.get("pointer"))
        .and_then(Value::as_str)
        .ok_or("path is \"pointer\" but KHR_animation_pointer.pointer is missing")?;
    let parts: Vec<&str> = pointer.split('/').collect();
    if let ["", "nodes", n, "translation"] = parts.as_slice() {
        if let Ok(n) = n.parse::<usize>() {
            if n >= nodes {
                return Err(format!(
                    "pointer {pointer:?} names node {n}, which does not exist"
                ));
            }
            return Ok((Target::Translation, Some(n)));
        }
    }
    Ok((Target::Pointer(pointer.to_string()), None))
}
