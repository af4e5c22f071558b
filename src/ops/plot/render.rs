//! Drawing the pictures with plotters: PNG through the bitmap backend (encoded with `image`),
//! SVG through the SVG backend, text in the embedded Ubuntu Light font.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::ops::series::{AFTER_COLOR, BEFORE_COLOR, TrackSeries, project};
use glam::DVec3;

/// Page size in pixels.
pub(crate) const WIDTH: u32 = 1200;
/// Page height in pixels.
pub(crate) const HEIGHT: u32 = 800;
/// Channels drawn on one page (a row of three panels each).
pub(crate) const ROWS: usize = 2;

/// The colour of the source's curves and dots.
pub(crate) const BEFORE: RGBColor = rgb(BEFORE_COLOR);
/// The colour of the baked curves and dots.
pub(crate) const AFTER: RGBColor = rgb(AFTER_COLOR);

const fn rgb(c: [u8; 3]) -> RGBColor {
    RGBColor(c[0], c[1], c[2])
}
const TARGET: RGBColor = RGBColor(90, 90, 90);
/// The colour of the heading arrows.
const HEADING: RGBColor = RGBColor(20, 150, 70);
const FONT: &str = "sans-serif";

/// The coordinates of every panel: `f64` on both axes.
type Plane =
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>;

/// One channel's row of panels.
pub(crate) struct ChannelPicture {
    pub title: String,
    pub before: Option<TrackSeries>,
    pub after: TrackSeries,
    /// `S(τ)` over the baked time range.
    pub target: Vec<(f64, f64)>,
    pub plane: (DVec3, DVec3, DVec3),
    /// `(position, unit heading)` of the baked node where it is oriented along its path.
    pub headings: Vec<(DVec3, DVec3)>,
    /// `(start, end)` times of the baked track's holds, shaded on the speed panel.
    pub holds: Vec<(f64, f64)>,
}

fn register_font() -> Result<(), String> {
    static DONE: std::sync::OnceLock<Result<(), String>> = std::sync::OnceLock::new();
    DONE.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT)
            .map_err(|_| "the embedded font does not load".to_string())
    })
    .clone()
}

fn err<E: std::fmt::Debug>(e: E) -> String {
    format!("drawing failed: {e:?}")
}

/// A padded range over the values.
fn range(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return 0.0..1.0;
    }
    let pad = ((hi - lo) * 0.06).max(1e-9 * (1.0 + hi.abs()));
    lo - pad..hi + pad
}

fn style(c: RGBColor, width: u32) -> ShapeStyle {
    ShapeStyle {
        color: c.to_rgba(),
        filled: false,
        stroke_width: width,
    }
}

/// Draws one page: a title line, then a row of three panels per channel.
fn draw_page<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    heading: &str,
    rows: &[&ChannelPicture],
) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let (top, body) = root.split_vertically(36);
    top.draw_text(heading, &(FONT, 20).into_text_style(&top), (12, 8))
        .map_err(err)?;
    let areas = body.split_evenly((rows.len().max(1), 3));
    for (r, pic) in rows.iter().enumerate() {
        let panels = &areas[r * 3..r * 3 + 3];
        speed_panel(&panels[0], pic)?;
        distance_panel(&panels[1], pic)?;
        plan_panel(&panels[2], pic)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

fn chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: String,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
) -> Result<ChartContext<'a, DB, Plane>, String> {
    ChartBuilder::on(area)
        .caption(caption, (FONT, 15))
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(56)
        .build_cartesian_2d(x, y)
        .map_err(err)
}

fn legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<'a, DB, Plane>,
) -> Result<(), String> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font((FONT, 12))
        .draw()
        .map_err(err)
}

fn speed_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    pic: &ChannelPicture,
) -> Result<(), String> {
    let all = pic
        .after
        .speed
        .iter()
        .chain(pic.before.iter().flat_map(|b| b.speed.iter()));
    let x = range(all.clone().map(|p| p.0));
    let y = range(all.map(|p| p.1).chain([0.0]));
    let (y0, y1) = (y.start, y.end);
    let mut c = chart(area, format!("speed: {}", pic.title), x, y)?;
    c.configure_mesh()
        .x_desc("time (s)")
        .y_desc("speed (units/s)")
        .label_style((FONT, 11))
        .draw()
        .map_err(err)?;
    if !pic.holds.is_empty() {
        let shade = BLACK.mix(0.08).filled();
        c.draw_series(
            pic.holds
                .iter()
                .map(|&(a, b)| Rectangle::new([(a, y0), (b, y1)], shade)),
        )
        .map_err(err)?
        .label("hold")
        .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 18, y + 5)], shade));
    }
    if let Some(b) = &pic.before {
        c.draw_series(LineSeries::new(b.speed.iter().copied(), style(BEFORE, 2)))
            .map_err(err)?
            .label("before")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style(BEFORE, 2)));
    }
    c.draw_series(LineSeries::new(
        pic.after.speed.iter().copied(),
        style(AFTER, 2),
    ))
    .map_err(err)?
    .label("after")
    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style(AFTER, 2)));
    legend(&mut c)
}

fn distance_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    pic: &ChannelPicture,
) -> Result<(), String> {
    let all = pic
        .after
        .distance
        .iter()
        .chain(pic.before.iter().flat_map(|b| b.distance.iter()));
    let x = range(all.map(|p| p.0));
    let mut c = chart(
        area,
        "distance along the path over its length".into(),
        x,
        -0.04..1.04,
    )?;
    c.configure_mesh()
        .x_desc("time (s)")
        .y_desc("s / L")
        .label_style((FONT, 11))
        .draw()
        .map_err(err)?;
    c.draw_series(DashedLineSeries::new(
        pic.target.iter().copied(),
        7,
        5,
        style(TARGET, 2),
    ))
    .map_err(err)?
    .label("target S(τ)")
    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style(TARGET, 2)));
    if let Some(b) = &pic.before {
        c.draw_series(LineSeries::new(
            b.distance.iter().copied(),
            style(BEFORE, 2),
        ))
        .map_err(err)?
        .label("before")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style(BEFORE, 2)));
    }
    c.draw_series(LineSeries::new(
        pic.after.distance.iter().copied(),
        style(AFTER, 2),
    ))
    .map_err(err)?
    .label("after")
    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style(AFTER, 2)));
    legend(&mut c)
}

fn plan_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    pic: &ChannelPicture,
) -> Result<(), String> {
    let to2 = |p: &DVec3| {
        let q = project(*p, pic.plane);
        (q.x, q.y)
    };
    let line: Vec<(f64, f64)> = pic.after.path.iter().map(to2).collect();
    let after: Vec<(f64, f64)> = pic.after.dots.iter().map(to2).collect();
    let before: Vec<(f64, f64)> = pic
        .before
        .iter()
        .flat_map(|b| b.dots.iter().map(to2))
        .collect();
    let before_line: Vec<(f64, f64)> = pic
        .before
        .iter()
        .flat_map(|b| b.path.iter().map(to2))
        .collect();
    let pts = || line.iter().chain(&before_line).chain(&after).chain(&before);
    // Equal scales on both axes, so the path is not distorted.
    let (x, y) = (range(pts().map(|p| p.0)), range(pts().map(|p| p.1)));
    let half = 0.5 * (x.end - x.start).max(y.end - y.start);
    let (cx, cy) = (0.5 * (x.start + x.end), 0.5 * (y.start + y.end));
    let mut c = chart(
        area,
        "path from above, a dot every equal time step".into(),
        cx - half..cx + half,
        cy - half..cy + half,
    )?;
    c.configure_mesh()
        .x_desc("first axis of the path's plane (units)")
        .y_desc("second axis (units)")
        .label_style((FONT, 11))
        .draw()
        .map_err(err)?;
    c.draw_series(LineSeries::new(line.iter().copied(), style(TARGET, 1)))
        .map_err(err)?;
    if !before.is_empty() {
        c.draw_series(before.iter().map(|&p| Circle::new(p, 5, BEFORE.filled())))
            .map_err(err)?
            .label("before")
            .legend(|(x, y)| Circle::new((x + 8, y), 4, BEFORE.filled()));
    }
    c.draw_series(after.iter().map(|&p| Circle::new(p, 3, AFTER.filled())))
        .map_err(err)?
        .label("after")
        .legend(|(x, y)| Circle::new((x + 8, y), 3, AFTER.filled()));
    let arrows = arrows(pic, 0.15 * half);
    if !arrows.is_empty() {
        c.draw_series(
            arrows
                .into_iter()
                .map(|a| PathElement::new(a, style(HEADING, 2))),
        )
        .map_err(err)?
        .label("heading")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], style(HEADING, 2)));
    }
    legend(&mut c)
}

/// The heading arrows of `pic` in the path's plane, `size` long: a shaft from the node's
/// position and two barbs at the tip. A heading across the plane is drawn shorter, as seen.
fn arrows(pic: &ChannelPicture, size: f64) -> Vec<Vec<(f64, f64)>> {
    pic.headings
        .iter()
        .filter_map(|&(p, d)| {
            let (a, b) = (project(p, pic.plane), project(p + d, pic.plane));
            let dir = b - a;
            if !(dir.length() > 1e-9) {
                return None;
            }
            let tip = a + dir * size;
            let back = dir.normalize() * (0.35 * size * dir.length().min(1.0));
            let side = back.perp() * 0.6;
            let pt = |v: glam::DVec2| (v.x, v.y);
            Some(vec![
                pt(a),
                pt(tip),
                pt(tip - back + side),
                pt(tip),
                pt(tip - back - side),
            ])
        })
        .collect()
}

/// The page files for `file` and `pages` pages: `FILE`, `FILE-2`, `FILE-3`, …
pub(crate) fn page_paths(file: &Path, pages: usize) -> Vec<PathBuf> {
    (0..pages)
        .map(|i| {
            if i == 0 {
                file.to_path_buf()
            } else {
                let stem = file.file_stem().unwrap_or_default().to_string_lossy();
                let ext = file
                    .extension()
                    .map(|e| format!(".{}", e.to_string_lossy()))
                    .unwrap_or_default();
                file.with_file_name(format!("{stem}-{}{ext}", i + 1))
            }
        })
        .collect()
}

/// Renders `pictures` into `file` (`.png` or `.svg`), `ROWS` channels a page, written in full
/// into `staged` (to be put in place by the caller), and returns the files.
pub(crate) fn render(
    heading: &str,
    pictures: &[ChannelPicture],
    file: &Path,
    staged: &mut crate::gltf::atomic::Staged,
) -> Result<Vec<PathBuf>, String> {
    register_font()?;
    let svg = file
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("svg"));
    let mut chunks: Vec<&[ChannelPicture]> = pictures.chunks(ROWS).collect();
    if chunks.is_empty() {
        // Nothing changed: one page that says so.
        chunks.push(&[]);
    }
    let paths = page_paths(file, chunks.len());
    for (i, (chunk, path)) in chunks.iter().zip(&paths).enumerate() {
        let heading = if chunks.len() > 1 {
            format!("{heading}  (page {} of {})", i + 1, chunks.len())
        } else {
            heading.to_string()
        };
        let rows: Vec<&ChannelPicture> = chunk.iter().collect();
        let bytes = if svg {
            let mut text = String::new();
            draw_page(
                SVGBackend::with_string(&mut text, (WIDTH, HEIGHT)).into_drawing_area(),
                &heading,
                &rows,
            )?;
            text.into_bytes()
        } else {
            let mut buf = vec![0u8; (WIDTH * HEIGHT * 3) as usize];
            draw_page(
                BitMapBackend::with_buffer(&mut buf, (WIDTH, HEIGHT)).into_drawing_area(),
                &heading,
                &rows,
            )?;
            let img = image::RgbImage::from_raw(WIDTH, HEIGHT, buf)
                .ok_or_else(|| "the page buffer has the wrong size".to_string())?;
            let mut png = Vec::new();
            img.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
                .map_err(|e| format!("PNG encoding failed: {e}"))?;
            png
        };
        let page = crate::gltf::atomic::prepare(path, |w| std::io::Write::write_all(w, &bytes))
            .map_err(|e| format!("'{}': cannot write: {e}", path.display()))?;
        staged.push(page);
    }
    Ok(paths)
}
