//! Before and after, side by side: one glTF file in which the original motion and the baked one
//! play at once, next to each other, with beads along every path, and a web page that plays it.
//!
//! [`compare`] takes an input and its baked version (baked in memory, or read from a file) and
//! builds, from the input:
//!
//! - for every scene root that holds a baked channel (or a mover along a spline), the original
//!   renamed `<name> (before)` and a copy of its whole subtree named `<name> (after)`, moved
//!   sideways ([`roots`]); roots without baked motion stay as they are, once;
//! - one animation named [`COMPARE_ANIMATION`] with the original channels on the `(before)`
//!   nodes and the baked ones on the `(after)` copies ([`animation`]); the input's animations
//!   are kept, and drive the original nodes (the `(before)` ones and the roots not copied);
//! - beads along each baked path, before and after ([`beads`]).
//!
//! [`Compared::save`] writes the file and, if asked, the page ([`page`]) next to it.

mod animation;
mod beads;
mod bounds;
mod data;
mod options;
mod page;
mod pairs;
mod roots;

use std::collections::BTreeSet;
use std::io::Write;
use std::path::Path;

use glam::DVec3;

use crate::error::{Error, ErrorKind, Result};
use crate::gltf::atomic::prepare;
use crate::gltf::names::animation_names;
use crate::gltf::scene::Hierarchy;
use crate::gltf::{Asset, SaveOptions, overwrite, uri};

pub use animation::COMPARE_ANIMATION;
pub use beads::{FAST_COLOR, SLOW_COLOR};
pub use options::{
    CompareOptions, CompareReport, ComparedChannel, ComparedRoot, DEFAULT_BEADS, DEFAULT_THREE_URL,
};

use animation::Source;

/// Most beads a path may have (`--beads`).
pub const MAX_BEADS: usize = 10_000;

/// A comparison built by [`compare`], ready to be written.
#[derive(Clone, Debug)]
pub struct Compared {
    asset: Asset,
    report: CompareReport,
    graphs: Vec<page::Graph>,
    /// The baked asset, whose files the output must not overwrite either.
    after: Asset,
}

/// Builds the comparison of `before` (an input) and `after` (its bake), as the module says.
///
/// Channels are paired as [`plot`](crate::ops::plot) pairs them: a translation channel of `after`
/// is baked when it differs from the channel of the same index and node in the animation it
/// comes from (the same name, or the name without `.baked`), or has none (a mover). When two
/// baked animations animate the same node and property, the first is compared and the others
/// are left out of the `compare` animation (the report's notes say so; `--animation` chooses).
///
/// # Errors
///
/// An [`Error`] naming `before`'s file when nothing was baked, the animations or the scene
/// cannot be read, or buffer 0 has no data for the new accessors; naming `after`'s file when its
/// nodes are not those of `before` (another scene) or its channels cannot be read; and
/// [`ErrorKind::Output`] for more than [`MAX_BEADS`] beads.
pub fn compare(before: &Asset, after: &Asset, options: &CompareOptions) -> Result<Compared> {
    let in_before = |k: ErrorKind| Error::new(before.path(), k);
    if options.beads > MAX_BEADS {
        return Err(in_before(ErrorKind::Output(format!(
            "{} beads a path asked for, at most {MAX_BEADS}",
            options.beads
        ))));
    }
    pairs::check_same_nodes(before, after).map_err(|k| Error::new(after.path(), k))?;
    let all_pairs = pairs::baked_pairs(before, after)?;
    if all_pairs.is_empty() {
        return Err(in_before(ErrorKind::Output(
            "no translation channel changed and no mover moved: nothing to compare".into(),
        )));
    }

    // One source per baked animation, in file order; one that animates what an earlier one
    // does is left out.
    let names = animation_names(&before.doc);
    let after_names = animation_names(&after.doc);
    let label = |names: &[Option<String>], i: usize| match &names[i] {
        Some(n) => format!("animation {i} ({n:?})"),
        None => format!("animation {i}"),
    };
    let mut sources: Vec<(Source, BTreeSet<animation::Key>)> = Vec::new();
    let mut seen = BTreeSet::new();
    let mut notes = Vec::new();
    for p in &all_pairs {
        let a = p.after.animation;
        if !seen.insert(a) {
            continue;
        }
        let source = Source {
            before: pairs::counterpart(&names, p.after.animation_name.as_deref(), a),
            after: a,
        };
        let keys = animation::keys_of(before, after, source);
        match sources.iter().find(|(_, k)| !k.is_disjoint(&keys)) {
            Some((first, _)) => notes.push(format!(
                "{} is not in the comparison: it animates what {} does (choose one with \
                 --animation)",
                label(&after_names, a),
                label(&after_names, first.after)
            )),
            None => sources.push((source, keys)),
        }
    }
    let kept: BTreeSet<usize> = sources.iter().map(|(s, _)| s.after).collect();
    let pairs: Vec<&pairs::BakedPair> = all_pairs
        .iter()
        .filter(|p| kept.contains(&p.after.animation))
        .collect();
    let sources: Vec<Source> = sources.into_iter().map(|(s, _)| s).collect();

    let h = Hierarchy::new(&before.doc).map_err(in_before)?;
    let node_of = |p: &pairs::BakedPair| p.after.node.expect("baked pairs have a node");
    let moving: Vec<usize> = pairs
        .iter()
        .map(|p| roots::root_of(&h, node_of(p)))
        .collect::<BTreeSet<_>>()
        .into_iter()
        .collect();
    let roots = roots::with_skin_partners(&before.doc, &h, &moving);

    // The scene's extent, paths included, decides the offset and the beads' size.
    let mut bounds = bounds::scene_bounds(&before.doc, &h);
    for p in &pairs {
        let parent = h.parent_world(node_of(p));
        for track in p.before_track.iter().chain([&p.after_track]) {
            for b in beads::along(track, parent, DVec3::ZERO, 200).positions {
                bounds.add(b);
            }
        }
    }
    let offset = options
        .offset
        .map(DVec3::from)
        .unwrap_or_else(|| bounds::side_offset(&bounds));

    let mut out = before.clone();
    let copied = roots::copy_roots(&mut out.doc, &roots, offset).map_err(in_before)?;
    let animation = animation::build(&mut out, before, after, &sources, &copied, offset)?;

    let mut report = CompareReport {
        roots: copied.roots.clone(),
        offset: offset.to_array(),
        animation,
        notes,
        ..CompareReport::default()
    };
    let mut graphs = Vec::new();
    let material = (options.beads > 0).then(|| beads::material(&mut out));
    for p in &pairs {
        let node = node_of(p);
        let name = roots::root_name(&before.doc, node);
        if let Some(material) = material {
            let n = options.beads;
            let parent = h.parent_world(node);
            let b = p
                .before_track
                .as_ref()
                .map(|t| beads::along(t, parent, DVec3::ZERO, n));
            let a = beads::along(&p.after_track, parent, offset, n);
            let speeds = b.iter().chain([&a]).flat_map(|x| x.speeds.iter().copied());
            let scale = speeds.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
                (lo.min(s), hi.max(s))
            });
            let radius = bead_radius(&a, bounds.diagonal());
            let mut added = Vec::new();
            if let Some(b) = &b {
                let label = format!("{name} beads (before)");
                added.push(
                    beads::add(&mut out, b, scale, radius, material, &label).map_err(in_before)?,
                );
            }
            let label = format!("{name} beads (after)");
            added.push(
                beads::add(&mut out, &a, scale, radius, material, &label).map_err(in_before)?,
            );
            report.beads += n * added.len();
            let root = roots::root_of(&h, node);
            for &scene in copied.scenes_of.get(&root).into_iter().flatten() {
                let s = out.doc.item_mut("scenes", scene).expect("a scene listed");
                let list = crate::gltf::json::array_mut(s, "nodes");
                list.extend(added.iter().map(|&i| serde_json::Value::from(i as u64)));
            }
        }
        report.channels.push(ComparedChannel {
            title: p.title.clone(),
            before_node: node,
            after_node: copied.copy_of[&node],
            keys_before: p.before_track.as_ref().map(crate::Track::len),
            keys_after: p.after_track.len(),
        });
        graphs.push(page::graph(
            &p.title,
            p.before_track.as_ref(),
            &p.after_track,
        ));
    }
    Ok(Compared {
        asset: out,
        report,
        graphs,
        after: after.clone(),
    })
}

/// The radius of the beads along a path: a third of the distance between beads at its mean
/// speed, at most 1.5 % of the scene's diagonal.
fn bead_radius(beads: &beads::Beads, diagonal: f64) -> f64 {
    let length: f64 = beads
        .positions
        .windows(2)
        .map(|w| w[0].distance(w[1]))
        .sum();
    let spacing = length / (beads.positions.len().max(2) - 1) as f64;
    let mut r = spacing / 3.0;
    if diagonal > 0.0 {
        r = r.min(0.015 * diagonal);
    }
    if r.is_finite() && r > 0.0 {
        r
    } else {
        0.01 * diagonal.max(1.0)
    }
}

impl Compared {
    /// The comparison as an asset (the input with the copies, the `compare` animation and the
    /// beads added).
    pub fn asset(&self) -> &Asset {
        &self.asset
    }

    /// What the comparison holds.
    pub fn report(&self) -> &CompareReport {
        &self.report
    }

    /// The page that plays the comparison written at `glb_url` (a URL relative to the page),
    /// loading three.js from the folder `three_url`.
    pub fn page(&self, glb_url: &str, three_url: &str) -> String {
        let title = self
            .asset
            .path()
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        page::render(
            &title,
            glb_url,
            three_url,
            self.report.animation,
            &self.graphs,
        )
    }

    /// Writes the comparison to `output` (`.glb`, or `.gltf` with a sidecar, or with its buffer
    /// embedded when the input's buffers all were) and, with `page`,
    /// the page `(FILE.html, three.js URL)` that plays it, with a URL relative to the page's
    /// folder. Every file is written in full before any is put in place.
    ///
    /// # Errors
    ///
    /// An [`Error`] naming the file at fault when a file would overwrite an input or a file an
    /// input reads (or another file of the comparison), the page does not end in `.html` or
    /// `.htm` or its folder does not exist, or writing fails (see [`Asset::save`]). Nothing is
    /// written then.
    pub fn save(&self, output: &Path, page: Option<(&Path, &str)>) -> Result<()> {
        let inputs = [self.asset.path(), self.after.path()].map(overwrite::entry);
        // A `.gltf` keeps its buffer embedded when the input's buffers all were.
        let options = SaveOptions {
            embed: self.asset.is_embedded(),
            ..SaveOptions::default()
        };
        let sidecar = overwrite::sidecar_of(output).filter(|_| !options.embed);
        let mut written: Vec<(&Path, &str)> = vec![(output, "output")];
        if let Some(s) = &sidecar {
            written.push((s, "sidecar"));
        }
        if let Some((html, _)) = page {
            let ext = html
                .extension()
                .and_then(|e| e.to_str())
                .map(str::to_ascii_lowercase);
            if !matches!(ext.as_deref(), Some("html" | "htm")) {
                return Err(Error::new(
                    html,
                    ErrorKind::Output("the page must end in .html or .htm".into()),
                ));
            }
            let folder = match html.parent() {
                Some(d) if !d.as_os_str().is_empty() => d,
                _ => Path::new("."),
            };
            if !folder.is_dir() {
                return Err(Error::new(
                    html,
                    ErrorKind::Output(format!(
                        "the page's folder '{}' does not exist",
                        folder.display()
                    )),
                ));
            }
            if written
                .iter()
                .any(|(p, _)| overwrite::entry(p) == overwrite::entry(html))
            {
                return Err(Error::new(
                    html,
                    ErrorKind::Output("the page would overwrite the comparison's file".into()),
                ));
            }
            written.push((html, "page"));
        }
        for (path, label) in &written {
            if inputs.contains(&overwrite::entry(path)) {
                return Err(Error::new(
                    path,
                    ErrorKind::Output(format!("the {label} would overwrite an input")),
                ));
            }
        }
        for asset in [&self.asset, &self.after] {
            for (path, _) in &written {
                overwrite::check_save(asset, path, None)
                    .map_err(|(at, m)| Error::new(at, ErrorKind::Output(m)))?;
            }
        }
        let mut staged = self.asset.stage(output, &options)?;
        if let Some((html, three_url)) = page {
            let dir = |p: &Path| {
                uri::normalize(match p.parent() {
                    Some(d) if !d.as_os_str().is_empty() => d,
                    _ => Path::new("."),
                })
            };
            let file = dir(output).join(output.file_name().unwrap_or_default());
            let glb_url = uri::encode_path(&uri::relative_to(&file, &dir(html)));
            let text = self.page(&glb_url, three_url);
            let pending = prepare(html, |w| w.write_all(text.as_bytes()))
                .map_err(|e| Error::new(html, ErrorKind::Write(e)))?;
            staged.push(pending);
        }
        staged
            .commit()
            .map_err(|(at, e)| Error::new(at, ErrorKind::Write(e)))
    }
}
