//! The comparison as a web page: the GLB played by three.js beside a speed-over-time graph of
//! every baked channel, before and after.
//!
//! The page is this project's own template (`page.html`) with the data filled in: three.js is
//! loaded from a URL (an import map for `three` and `three/addons/`), the GLB by a URL relative
//! to the page, and the graphs' numbers are embedded as JSON, so the page is one file that
//! needs nothing else from this tool.

use serde::Serialize;

use crate::math::track::Track;
use crate::ops::series;

const TEMPLATE: &str = include_str!("page.html");

/// One channel's speed over time, before (absent for a mover along a spline) and after.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub(crate) struct Graph {
    pub title: String,
    /// `[t, speed]` pairs.
    pub before: Option<Vec<[f32; 2]>>,
    pub after: Vec<[f32; 2]>,
}

/// The speed curves `plot` draws for a channel.
pub(crate) fn graph(title: &str, before: Option<&Track>, after: &Track) -> Graph {
    let speed = |t: &Track| {
        series::track_series(t)
            .speed
            .into_iter()
            .map(|(t, v)| [t as f32, v as f32])
            .collect()
    };
    Graph {
        title: title.to_string(),
        before: before.map(speed),
        after: speed(after),
    }
}

#[derive(Serialize)]
struct Data<'a> {
    glb: &'a str,
    animation: usize,
    clip: &'a str,
    before_color: String,
    after_color: String,
    graphs: &'a [Graph],
}

#[derive(Serialize)]
struct ImportMap {
    imports: Imports,
}

#[derive(Serialize)]
struct Imports {
    three: String,
    #[serde(rename = "three/addons/")]
    addons: String,
}

/// JSON safe inside a `<script>` element: no `<` (so no `</script>` or `<!--`), written as the
/// JSON escape `\u003c` (only strings can hold one).
fn script_json(value: &impl Serialize) -> String {
    serde_json::to_string(value)
        .expect("plain data serializes")
        .replace('<', "\\u003c")
}

/// Text safe in HTML content and attribute values.
fn html_text(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

fn hex([r, g, b]: [u8; 3]) -> String {
    format!("#{r:02x}{g:02x}{b:02x}")
}

/// The page for the GLB at `glb_url` (relative to the page) whose animation `animation` is the
/// comparison, loading three.js from the folder `three_url` (a `/` is added when it has none).
pub(crate) fn render(
    title: &str,
    glb_url: &str,
    three_url: &str,
    animation: usize,
    graphs: &[Graph],
) -> String {
    let base = if three_url.ends_with('/') {
        three_url.to_string()
    } else {
        format!("{three_url}/")
    };
    let map = ImportMap {
        imports: Imports {
            three: format!("{base}build/three.module.js"),
            addons: format!("{base}examples/jsm/"),
        },
    };
    let data = Data {
        glb: glb_url,
        animation,
        clip: super::COMPARE_ANIMATION,
        before_color: hex(crate::ops::series::BEFORE_COLOR),
        after_color: hex(crate::ops::series::AFTER_COLOR),
        graphs,
    };
    fill(
        TEMPLATE,
        &[
            ("TITLE", html_text(title)),
            ("IMPORT_MAP", script_json(&map)),
            ("DATA", script_json(&data)),
        ],
    )
}

/// `template` with every `{{KEY}}` replaced by its value, in one pass (a value that holds
/// `{{…}}` is not filled again). An unknown key is left as it is.
fn fill(template: &str, values: &[(&str, String)]) -> String {
    let mut out =
        String::with_capacity(template.len() + values.iter().map(|v| v.1.len()).sum::<usize>());
    let mut rest = template;
    while let Some(start) = rest.find("{{") {
        out.push_str(&rest[..start]);
        let after = &rest[start + 2..];
        match after.find("}}").and_then(|end| {
            let key = &after[..end];
            values
                .iter()
                .find(|(k, _)| *k == key)
                .map(|(_, v)| (end, v))
        }) {
            Some((end, v)) => {
                out.push_str(v);
                rest = &after[end + 2..];
            }
            None => {
                out.push_str("{{");
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_page_holds_its_data_safely() {
        let graphs = [Graph {
            title: "a </script><b> & c".into(),
            before: None,
            after: vec![[0.0, 1.0], [1.0, 1.0]],
        }];
        let page = render(
            "x <y>",
            "out dir/c.glb",
            "https://example.org/three",
            3,
            &graphs,
        );
        assert!(page.contains("<title>arcbake compare: x &lt;y&gt;</title>"));
        assert!(page.contains(r#""three":"https://example.org/three/build/three.module.js""#));
        assert!(page.contains(r#""three/addons/":"https://example.org/three/examples/jsm/""#));
        assert!(!page.contains("</script><b>"));
        assert!(page.contains(r#""animation":3"#) && page.contains(r#""glb":"out dir/c.glb""#));
        assert!(!page.contains("{{"), "every placeholder is filled");
        assert_eq!(
            fill(
                "a {{X}} b {{Y}} {{Z",
                &[("X", "{{Y}}".into()), ("Y", "2".into())]
            ),
            "a {{Y}} b 2 {{Z"
        );
        let start = page.find(r#"id="arcbake-data">"#).unwrap() + 18;
        let end = start + page[start..].find("</script>").unwrap();
        let data: serde_json::Value = serde_json::from_str(&page[start..end]).unwrap();
        assert_eq!(data["graphs"][0]["title"], "a </script><b> & c");
    }
}
