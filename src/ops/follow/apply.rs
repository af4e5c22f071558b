//! Baking the planned bindings: each path resampled by arc length under its speed curve, the
//! keys moved into the mover's parent space and encoded, and what happened reported.

use std::collections::BTreeSet;

use glam::DMat4;
use rayon::prelude::*;

use super::transform::transform_track;
use super::write::{Baked, write};
use super::{FollowReport, Planned};
use crate::error::ErrorKind;
use crate::gltf::Asset;
use crate::gltf::document::Document;
use crate::gltf::names::node_place;
use crate::gltf::sampler;
use crate::math::reparam::{Reparameterized, Skip, reparameterize_path};
use crate::ops::orient::{Orientation, turn};
use crate::ops::record::Record;
use crate::ops::report::{Reason, Status};

/// What [`apply`] did.
#[derive(Debug, Default)]
pub(crate) struct Outcome {
    pub reports: Vec<FollowReport>,
    /// `(animation, channel)` of every channel written, which the regular bake leaves alone.
    pub generated: BTreeSet<(usize, usize)>,
    pub notes: Vec<String>,
}

/// Bakes every planned binding into its animation (on all cores; each result is encoded at once
/// and its track dropped, so that many movers hold their keys once).
///
/// # Errors
///
/// [`ErrorKind::Output`] when the duration or velocity the caller asked for would collapse a
/// motion to one key; otherwise as [`write()`].
pub(crate) fn apply(
    asset: &mut Asset,
    planned: Vec<Planned>,
    record: bool,
) -> Result<Outcome, ErrorKind> {
    let mut outcome = Outcome::default();
    if planned.is_empty() {
        return Ok(outcome);
    }
    let doc = &asset.doc;
    let results: Vec<Result<(FollowReport, Option<Baked>), ErrorKind>> = planned
        .into_par_iter()
        .map(|p| bake_one(doc, p, record))
        .collect();
    let mut baked = Vec::new();
    for r in results {
        let (report, b) = r?;
        outcome.reports.push(report);
        baked.extend(b);
    }
    let written = write(asset, baked)?;
    outcome.generated = written.generated;
    outcome.notes = written.notes;
    Ok(outcome)
}

/// One binding resampled: its report, and its keys unless it was skipped.
fn bake_one(
    doc: &Document,
    p: Planned,
    record: bool,
) -> Result<(FollowReport, Option<Baked>), ErrorKind> {
    let mut report = FollowReport {
        binding: p.info.clone(),
        kind: p.kind,
        status: Status::Skipped,
        message: None,
        reason: None,
        keys_out: None,
        t0_out: None,
        t1_out: None,
        path_length: None,
        speed_cv_after: None,
        arclen_error: None,
        corner_keys: None,
        orientation: None,
        notes: p.notes,
    };
    let start = p.info.start as f32;
    let result = reparameterize_path(&p.world, &p.corners, start, &p.reparam).and_then(|mut r| {
        r.track = transform_track(&r.track, &p.to_parent).ok_or(Skip::OutOfRange)?;
        Ok(r)
    });
    match result {
        Err(skip) if p.timing_asked && p.reparam.refusal(skip).is_some() => {
            Err(ErrorKind::Output(format!(
                "{}: {}",
                node_place(doc, p.info.mover),
                p.reparam.refusal(skip).unwrap_or_default()
            )))
        }
        Err(skip) => {
            report.reason = Some(Reason::from(skip));
            report.message = Some(skip.to_string());
            Ok((report, None))
        }
        Ok(r) => {
            baked_report(&mut report, &r);
            let orientation = Orientation {
                path: &p.world,
                corners: &p.corners,
                to_world: DMat4::IDENTITY,
                parent_world: p.parent_world,
                mode: p.orient.mode,
                forward: p.forward,
                options: &p.orient,
            };
            let turned = turn(&orientation, &r, &p.reparam);
            let rotation = turned.and_then(|t| {
                report.orientation = Some(t.report);
                t.encoded
            });
            let baked = Baked {
                info: p.info,
                interpolation: r.track.interpolation(),
                encoded: sampler::accessors(&r.track),
                record: record.then(|| Record::of_bake(&p.reparam, &r).to_value()),
                rotation,
            };
            Ok((report, Some(baked)))
        }
    }
}

/// What `report` says of a baked binding.
fn baked_report(report: &mut FollowReport, r: &Reparameterized) {
    let t = &r.track;
    report.status = Status::Baked;
    report.keys_out = Some(t.len());
    report.t0_out = Some(t.start());
    report.t1_out = Some(t.end());
    report.path_length = Some(r.length);
    report.speed_cv_after = Some(r.speed_after.cv);
    report.arclen_error = Some(r.arclen_error);
    report.corner_keys = Some(r.corners);
}
