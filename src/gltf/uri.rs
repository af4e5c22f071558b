//! URIs in glTF: `data:` URIs, relative references (percent-encoded), and rewriting them.

use std::path::{Component, Path, PathBuf};

use base64::Engine;
use percent_encoding::{AsciiSet, CONTROLS, percent_decode_str, utf8_percent_encode};

/// Characters to escape in a relative URI path (RFC 3986 reserved or unsafe ones, but not `/`).
const PATH: &AsciiSet = &CONTROLS
    .add(b' ')
    .add(b'"')
    .add(b'#')
    .add(b'%')
    .add(b'<')
    .add(b'>')
    .add(b'?')
    .add(b'[')
    .add(b'\\')
    .add(b']')
    .add(b'^')
    .add(b'`')
    .add(b'{')
    .add(b'|')
    .add(b'}');

/// A glTF `uri` value, classified.
#[derive(Debug, PartialEq)]
pub(crate) enum Uri {
    /// `data:[mime][;base64],payload`, decoded.
    Data(Vec<u8>),
    /// A relative reference, percent-decoded into a path.
    Relative(PathBuf),
    /// An absolute URI with a scheme (`http:`, `file:`, …).
    Absolute(String),
}

/// Classifies and decodes `uri`.
///
/// # Errors
///
/// A description when a `data:` URI is malformed or its base64 does not decode.
pub(crate) fn parse(uri: &str) -> Result<Uri, String> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let (meta, payload) = rest
            .split_once(',')
            .ok_or_else(|| "data URI has no ',' before its payload".to_string())?;
        if meta.ends_with(";base64") {
            let cleaned: String = payload
                .chars()
                .filter(|c| !c.is_ascii_whitespace())
                .collect();
            let engine = base64::engine::GeneralPurpose::new(
                &base64::alphabet::STANDARD,
                base64::engine::GeneralPurposeConfig::new()
                    .with_decode_padding_mode(base64::engine::DecodePaddingMode::Indifferent)
                    .with_decode_allow_trailing_bits(true),
            );
            return engine
                .decode(cleaned.as_bytes())
                .map(Uri::Data)
                .map_err(|e| format!("data URI base64 does not decode: {e}"));
        }
        return Ok(Uri::Data(percent_decode_str(payload).collect()));
    }
    if has_scheme(uri) {
        return Ok(Uri::Absolute(uri.to_string()));
    }
    let path = percent_decode_str(uri)
        .decode_utf8()
        .map_err(|_| format!("URI {uri:?} is not UTF-8 after percent-decoding"))?;
    // A query or fragment is not part of the file name.
    let path = path.split(['?', '#']).next().unwrap_or("");
    Ok(Uri::Relative(PathBuf::from(path)))
}

/// Whether `uri` starts with `scheme:` (RFC 3986: a letter, then letters, digits, `+ - .`).
fn has_scheme(uri: &str) -> bool {
    let Some((scheme, _)) = uri.split_once(':') else {
        return false;
    };
    let mut chars = scheme.chars();
    // A single letter followed by ':' is a Windows drive, not a scheme.
    scheme.len() > 1
        && chars.next().is_some_and(|c| c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || matches!(c, '+' | '-' | '.'))
}

/// Base64 `data:` URI for a buffer.
pub(crate) fn data_uri(bytes: &[u8]) -> String {
    let mut s = String::from("data:application/octet-stream;base64,");
    base64::engine::general_purpose::STANDARD.encode_string(bytes, &mut s);
    s
}

/// Base64 `data:` URI of bytes of the media type `mime` (an image).
pub(crate) fn data_uri_of(mime: &str, bytes: &[u8]) -> String {
    let mut s = format!("data:{mime};base64,");
    base64::engine::general_purpose::STANDARD.encode_string(bytes, &mut s);
    s
}

/// A relative path as a percent-encoded URI reference with `/` separators.
pub(crate) fn encode_path(path: &Path) -> String {
    let parts: Vec<String> = path
        .components()
        .map(|c| match c {
            Component::ParentDir => "..".to_string(),
            Component::CurDir => ".".to_string(),
            other => utf8_percent_encode(&other.as_os_str().to_string_lossy(), PATH).to_string(),
        })
        .collect();
    parts.join("/")
}

/// The path of `target` relative to the folder `from` (both absolute and lexically normal).
pub(crate) fn relative_to(target: &Path, from: &Path) -> PathBuf {
    let t: Vec<Component> = target.components().collect();
    let f: Vec<Component> = from.components().collect();
    let common = t.iter().zip(&f).take_while(|(a, b)| a == b).count();
    let mut out = PathBuf::new();
    for _ in common..f.len() {
        out.push("..");
    }
    for c in &t[common..] {
        out.push(c.as_os_str());
    }
    out
}

/// `path` made absolute (against the current directory) and lexically normalized: `.` removed,
/// `..` applied. Symbolic links are not resolved.
pub(crate) fn normalize(path: &Path) -> PathBuf {
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let mut out = PathBuf::new();
    for c in absolute.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                out.pop();
            }
            other => out.push(other.as_os_str()),
        }
    }
    out
}

/// `p` with `/` between its components, whatever the platform (for globs, shards and keys).
pub(crate) fn slash_path(p: &Path) -> String {
    p.components()
        .map(|c| c.as_os_str().to_string_lossy())
        .collect::<Vec<_>>()
        .join("/")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classifies_uris() {
        assert_eq!(
            parse("data:application/octet-stream;base64,AAEC").unwrap(),
            Uri::Data(vec![0, 1, 2])
        );
        assert_eq!(
            parse("data:application/gltf-buffer;base64,AAE").unwrap(),
            Uri::Data(vec![0, 1])
        );
        assert_eq!(parse("data:,a%20b").unwrap(), Uri::Data(b"a b".to_vec()));
        assert!(parse("data:;base64,***").is_err());
        assert_eq!(
            parse("my%20buffer.bin").unwrap(),
            Uri::Relative(PathBuf::from("my buffer.bin"))
        );
        assert_eq!(
            parse("sub/tex.png?v=2").unwrap(),
            Uri::Relative(PathBuf::from("sub/tex.png"))
        );
        assert!(matches!(
            parse("https://x/y.bin").unwrap(),
            Uri::Absolute(_)
        ));
        assert!(matches!(parse("C:/x.bin").unwrap(), Uri::Relative(_)));
    }

    #[test]
    fn relative_paths_and_encoding() {
        let rel = relative_to(Path::new("/a/b/tex/c d.png"), Path::new("/a/out/deep"));
        assert_eq!(rel, PathBuf::from("../../b/tex/c d.png"));
        assert_eq!(encode_path(&rel), "../../b/tex/c%20d.png");
        assert_eq!(
            relative_to(Path::new("/a/x.bin"), Path::new("/a")),
            PathBuf::from("x.bin")
        );
        assert_eq!(normalize(Path::new("/a/./b/../c")), PathBuf::from("/a/c"));
    }
}
