//! A bound on XML element nesting, checked on the raw text before any tree is built: a deep
//! document (10,000 nested elements) would otherwise exhaust a worker's stack in the recursive
//! walks over the tree. The scan is an explicit loop, not recursion.

/// Deepest element nesting accepted in a URDF or SRDF document (elements, the root counted).
pub const MAX_XML_DEPTH: usize = 256;

/// The deepest element nesting of `text`, or `Err(depth)` as soon as it passes `limit`.
/// Comments, CDATA, processing instructions and declarations are skipped; quoted attribute
/// values may hold `>`. Malformed text is left for the XML parser to report.
pub fn max_depth(text: &str, limit: usize) -> Result<usize, usize> {
    let bytes = text.as_bytes();
    let (mut i, mut depth, mut deepest) = (0usize, 0usize, 0usize);
    let skip_to = |from: usize, end: &str| text[from..].find(end).map_or(bytes.len(), |k| from + k + end.len());
    while let Some(k) = text[i..].find('<') {
        let at = i + k;
        let rest = &text[at..];
        if rest.starts_with("<!--") {
            i = skip_to(at + 4, "-->");
        } else if rest.starts_with("<![CDATA[") {
            i = skip_to(at + 9, "]]>");
        } else if rest.starts_with("<?") {
            i = skip_to(at + 2, "?>");
        } else if rest.starts_with("<!") {
            i = skip_to(at + 2, ">");
        } else if rest.starts_with("</") {
            depth = depth.saturating_sub(1);
            i = skip_to(at + 2, ">");
        } else {
            // A start tag: find its end outside quoted attribute values.
            let (mut j, mut quote) = (at + 1, None::<u8>);
            while j < bytes.len() {
                match (quote, bytes[j]) {
                    (None, b'"' | b'\'') => quote = Some(bytes[j]),
                    (Some(q), c) if c == q => quote = None,
                    (None, b'>') => break,
                    _ => {}
                }
                j += 1;
            }
            let empty = j > at + 1 && bytes.get(j - 1) == Some(&b'/');
            if !empty {
                depth += 1;
                deepest = deepest.max(depth);
                if depth > limit {
                    return Err(depth);
                }
            }
            i = (j + 1).min(bytes.len());
        }
    }
    Ok(deepest)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn nested(n: usize) -> String {
        format!("<robot name=\"r\">{}{}</robot>", "<a>".repeat(n), "</a>".repeat(n))
    }

    #[test]
    fn depth_counts_open_elements_and_skips_comments_cdata_and_empty_tags() {
        assert_eq!(max_depth("<robot/>", 10), Ok(0));
        assert_eq!(max_depth("<r><a/><b x='>'><c></c></b></r>", 10), Ok(3));
        assert_eq!(max_depth("<r><!-- <a><a><a> --><![CDATA[<b><b>]]><?pi <c>?></r>", 10), Ok(1));
        assert_eq!(max_depth(&nested(3), 10), Ok(4));
    }

    #[test]
    fn nesting_beyond_the_limit_stops_the_scan_at_the_first_element_too_deep() {
        assert_eq!(max_depth(&nested(MAX_XML_DEPTH - 1), MAX_XML_DEPTH), Ok(MAX_XML_DEPTH));
        assert_eq!(max_depth(&nested(MAX_XML_DEPTH), MAX_XML_DEPTH), Err(MAX_XML_DEPTH + 1));
        assert_eq!(max_depth(&nested(100_000), MAX_XML_DEPTH), Err(MAX_XML_DEPTH + 1));
    }
}
