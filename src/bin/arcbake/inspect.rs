//! `arcbake inspect`: the motion paths of a file as a table (or JSON), then its spline paths and
//! bindings.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use arcbake::{Access, ErrorKind, Inspection};
use serde::Serialize;

use crate::Failure;
use crate::cli::InspectArgs;
use crate::plot::warn_notes;
use crate::show::{fixed, label, lines, name};

#[derive(Serialize)]
struct InspectJson {
    input: String,
    #[serde(flatten)]
    inspection: Inspection,
}

/// Every file of the inputs (folders searched as `bake` searches them), one table each under a
/// header naming it when there are several; a file that cannot be read is an `error:` line and
/// the others go on (exit 1 at the end). `--json`: one object for one file, else an array.
pub(crate) fn run(args: &InspectArgs) -> Result<ExitCode, Failure> {
    let allowed = args.settings.settings.allowed_folders();
    let mut files: Vec<(PathBuf, Access)> = Vec::new();
    let mut failed = false;
    for input in &args.inputs {
        if input.is_dir() {
            match arcbake::discover_with(std::slice::from_ref(input), None, &[], &allowed) {
                Ok(found) => files.extend(found.into_iter().map(|f| {
                    let access = f.access(&f.settings(&args.settings.settings));
                    (f.input, access)
                })),
                Err(e) => {
                    failed = true;
                    print_error(&e)?;
                }
            }
        } else {
            files.push((input.clone(), Access::for_file(input).allow(&allowed)));
        }
    }
    let several = files.len() > 1;
    let mut docs = Vec::new();
    let mut out = std::io::stdout().lock();
    for (i, (path, access)) in files.iter().enumerate() {
        let inspection = match arcbake::load_with(path, access).and_then(|asset| {
            warn_notes(path, &asset).map_err(|e| arcbake::Error::new(path, ErrorKind::Write(e)))?;
            arcbake::inspect(&asset)
        }) {
            Ok(inspection) => inspection,
            Err(e) => {
                failed = true;
                out.flush()?;
                print_error(&e)?;
                continue;
            }
        };
        if args.json {
            docs.push(InspectJson {
                input: path.display().to_string(),
                inspection,
            });
            continue;
        }
        if several {
            if i > 0 {
                writeln!(out)?;
            }
            writeln!(out, "== {} ==", name(path))?;
        }
        print_one(&mut out, path, &inspection)?;
    }
    if args.json {
        match (several, docs.as_slice()) {
            (false, [doc]) => serde_json::to_writer_pretty(&mut out, doc),
            (false, []) => Ok(()),
            _ => serde_json::to_writer_pretty(&mut out, &docs),
        }
        .map_err(std::io::Error::from)?;
        if several || !docs.is_empty() {
            writeln!(out)?;
        }
    }
    Ok(if failed {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

/// An `error:` line for a file that cannot be inspected.
fn print_error(e: &arcbake::Error) -> std::io::Result<()> {
    let text = if e.is_of_run() {
        e.kind().to_string()
    } else {
        format!("{}: {}", name(e.path()), e.kind())
    };
    writeln!(std::io::stderr(), "{}", lines("error: ", &text))
}

/// One file's table, spline paths and bindings.
fn print_one(out: &mut impl Write, path: &Path, inspection: &Inspection) -> std::io::Result<()> {
    let paths = &inspection.paths;
    if paths.is_empty() {
        writeln!(out, "{}: no translation channels", name(path))?;
    } else {
        print_table(out, paths)?;
    }
    print_holds_and_joints(out, paths)?;
    print_records(out, paths)?;
    print_splines(out, inspection)?;
    print_bindings(out, inspection)
}

/// The holds of each path that has some, and the paths on skin joints (which `bake` leaves as
/// they are unless `--node` names the joint).
fn print_holds_and_joints(
    out: &mut impl Write,
    paths: &[arcbake::PathInfo],
) -> std::io::Result<()> {
    let place = |p: &arcbake::PathInfo| {
        format!(
            "{} / {}",
            label(p.animation_name.as_deref(), Some(p.animation)),
            label(p.node_name.as_deref(), p.node)
        )
    };
    let held: Vec<_> = paths.iter().filter(|p| !p.holds.is_empty()).collect();
    if !held.is_empty() {
        writeln!(out, "\nholds (kept in place by --holds pin, the default):")?;
        for p in held {
            let spans: Vec<String> = p
                .holds
                .iter()
                .map(|&(a, b)| format!("{}–{} s", fixed(a.into(), 3), fixed(b.into(), 3)))
                .collect();
            writeln!(out, "  {}: {}", place(p), spans.join(", "))?;
        }
    }
    let joints: Vec<String> = paths.iter().filter(|p| p.skin_joint).map(place).collect();
    if !joints.is_empty() {
        writeln!(
            out,
            "\nskin joints ({} translation {}, not baked unless --node names the joint):",
            joints.len(),
            if joints.len() == 1 {
                "channel"
            } else {
                "channels"
            }
        )?;
        for j in joints {
            writeln!(out, "  {j}")?;
        }
    }
    Ok(())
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
            // Rounding noise has no length or speed worth a number.
            let number = |v: f64| if p.noise { "-".into() } else { fixed(v, 4) };
            [
                label(p.animation_name.as_deref(), Some(p.animation)),
                label(p.node_name.as_deref(), p.node),
                p.interpolation.clone(),
                p.keys.to_string(),
                fixed(p.t0.into(), 3),
                fixed(p.t1.into(), 3),
                if p.noise {
                    "noise".into()
                } else {
                    fixed(p.length, 4)
                },
                number(p.speed.min),
                number(p.speed.mean),
                number(p.speed.max),
                number(p.speed.cv),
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
