//! `arcbake inspect`: the motion paths of a file as a table (or JSON), then its spline paths and
//! bindings.

use std::io::Write;
use std::process::ExitCode;

use arcbake::{Access, Inspection};
use serde::Serialize;

use crate::Failure;
use crate::cli::InspectArgs;
use crate::plot::warn_notes;
use crate::show::{fixed, label, name};

#[derive(Serialize)]
struct InspectJson<'a> {
    input: String,
    #[serde(flatten)]
    inspection: &'a Inspection,
}

pub(crate) fn run(args: &InspectArgs) -> Result<ExitCode, Failure> {
    let access = Access::for_file(&args.input).allow(args.settings.settings.allowed_folders());
    let asset = arcbake::load_with(&args.input, &access)?;
    warn_notes(&args.input, &asset)?;
    let inspection = arcbake::inspect(&asset)?;
    let mut out = std::io::stdout().lock();
    if args.json {
        let doc = InspectJson {
            input: args.input.display().to_string(),
            inspection: &inspection,
        };
        serde_json::to_writer_pretty(&mut out, &doc).map_err(std::io::Error::from)?;
        writeln!(out)?;
        return Ok(ExitCode::SUCCESS);
    }
    let paths = &inspection.paths;
    if paths.is_empty() {
        writeln!(out, "{}: no translation channels", name(&args.input))?;
    } else {
        print_table(&mut out, paths)?;
    }
    print_records(&mut out, paths)?;
    print_splines(&mut out, &inspection)?;
    print_bindings(&mut out, &inspection)?;
    Ok(ExitCode::SUCCESS)
}

/// How the baked paths were baked, from their samplers' records.
fn print_records(out: &mut impl Write, paths: &[arcbake::PathInfo]) -> std::io::Result<()> {
    let recorded: Vec<_> = paths
        .iter()
        .filter_map(|p| p.record.as_ref().map(|r| (p, r)))
        .collect();
    if recorded.is_empty() {
        return Ok(());
    }
    writeln!(
        out,
        "
baked with:"
    )?;
    for (p, r) in recorded {
        let speed = match &r.table {
            Some(keys) => format!("table ({} keys)", keys.len()),
            None => r.speed.clone(),
        };
        writeln!(
            out,
            "  {} / {}: speed {speed}, {} fps, {}, keys {}, holds {}, retime {}, t0 {}, t1 {}, \
             length {}, arcbake {}",
            label(p.animation_name.as_deref(), Some(p.animation)),
            label(p.node_name.as_deref(), p.node),
            arcbake::short_number(r.fps),
            r.interpolation,
            r.keys,
            r.holds,
            r.retime,
            fixed(r.t0, 3),
            fixed(r.t1, 3),
            fixed(r.length, 4),
            r.version
        )?;
    }
    Ok(())
}

/// The spline nodes: kind, source, points, open or closed, length.
fn print_splines(out: &mut impl Write, inspection: &Inspection) -> std::io::Result<()> {
    if inspection.splines.is_empty() {
        return Ok(());
    }
    writeln!(out, "\nspline paths:")?;
    for s in &inspection.splines {
        writeln!(
            out,
            "  {}: {} from {}, {} points, {}, length {}",
            label(s.node_name.as_deref(), Some(s.node)),
            s.kind,
            s.source,
            s.points,
            if s.closed { "closed" } else { "open" },
            fixed(s.length, 4)
        )?;
    }
    Ok(())
}

/// The bindings: mover, path, timing, speed curve, animation, orientation.
fn print_bindings(out: &mut impl Write, inspection: &Inspection) -> std::io::Result<()> {
    if inspection.bindings.is_empty() {
        return Ok(());
    }
    writeln!(out, "\nbindings:")?;
    for b in &inspection.bindings {
        let time = match (b.duration, b.velocity) {
            (Some(d), _) => format!("{} s", arcbake::short_number(d)),
            (None, Some(v)) => format!("{} units/s", arcbake::short_number(v)),
            (None, None) => format!("{} s (default)", arcbake::DEFAULT_FOLLOW_DURATION),
        };
        let orient = if b.orient == "none" {
            String::new()
        } else {
            format!(", orient {}", b.orient)
        };
        writeln!(
            out,
            "  {} follows {}: {time} from {} s, {}, into '{}'{orient}",
            label(b.mover_name.as_deref(), Some(b.mover)),
            label(b.path_name.as_deref(), Some(b.path)),
            arcbake::short_number(b.start),
            b.speed,
            b.animation
        )?;
    }
    Ok(())
}

fn print_table(out: &mut impl Write, paths: &[arcbake::PathInfo]) -> std::io::Result<()> {
    let rows: Vec<[String; 11]> = paths
        .iter()
        .map(|p| {
            [
                label(p.animation_name.as_deref(), Some(p.animation)),
                label(p.node_name.as_deref(), p.node),
                p.interpolation.clone(),
                p.keys.to_string(),
                fixed(p.t0.into(), 3),
                fixed(p.t1.into(), 3),
                fixed(p.length, 4),
                fixed(p.speed.min, 4),
                fixed(p.speed.mean, 4),
                fixed(p.speed.max, 4),
                fixed(p.speed.cv, 4),
            ]
        })
        .collect();
    let header = [
        "animation",
        "node",
        "interp",
        "keys",
        "t0",
        "t1",
        "length",
        "speed min",
        "mean",
        "max",
        "cv",
    ];
    let mut widths: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for r in &rows {
        for (w, c) in widths.iter_mut().zip(r) {
            *w = (*w).max(c.chars().count());
        }
    }
    let line = |cells: Vec<&str>| -> String {
        cells
            .iter()
            .zip(&widths)
            .enumerate()
            .map(|(i, (c, w))| {
                if i < 3 {
                    format!("{c:<w$}")
                } else {
                    format!("{c:>w$}")
                }
            })
            .collect::<Vec<_>>()
            .join("  ")
    };
    writeln!(out, "{}", line(header.to_vec()).trim_end())?;
    for r in &rows {
        writeln!(
            out,
            "{}",
            line(r.iter().map(String::as_str).collect()).trim_end()
        )?;
    }
    Ok(())
}
