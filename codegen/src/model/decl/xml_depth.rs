//! The nesting depth of an XML document, read without recursion before the URDF reader sees
//! it: that reader descends once per nested element, so a document of 20,000 nested
//! elements would overflow the stack of the build step or the command.

/// The deepest nesting of elements a URDF may have (URDFs nest four or five deep).
pub const MAX_XML_DEPTH: usize = 64;

/// An error when `xml` nests elements deeper than [`MAX_XML_DEPTH`]: the line it passes the
/// depth on. Comments, CDATA sections, processing instructions and declarations are skipped;
/// quoted attribute values may hold `>`.
pub fn check_depth(xml: &str) -> Result<(), String> {
    let b = xml.as_bytes();
    let mut depth = 0usize;
    let mut i = 0;
    let skip_to = |from: usize, end: &[u8]| -> usize {
        b[from..]
            .windows(end.len())
            .position(|w| w == end)
            .map_or(b.len(), |k| from + k + end.len())
    };
    while let Some(k) = b[i..].iter().position(|&c| c == b'<') {
        let at = i + k;
        let rest = &b[at..];
        i = if rest.starts_with(b"<!--") {
            skip_to(at + 4, b"-->")
        } else if rest.starts_with(b"<![CDATA[") {
            skip_to(at + 9, b"]]>")
        } else if rest.starts_with(b"<?") {
            skip_to(at + 2, b"?>")
        } else if rest.starts_with(b"<!") {
            skip_to(at + 2, b">")
        } else if rest.starts_with(b"</") {
            depth = depth.saturating_sub(1);
            skip_to(at + 2, b">")
        } else {
            let end = tag_end(b, at + 1);
            if b.get(end.wrapping_sub(2)) != Some(&b'/') {
                depth += 1;
                if depth > MAX_XML_DEPTH {
                    let line = xml[..at].matches('\n').count() + 1;
                    return Err(format!(
                        "its elements nest more than {MAX_XML_DEPTH} deep (line {line}); a URDF \
                         nests a few levels"
                    ));
                }
            }
            end
        };
    }
    Ok(())
}

/// The index after the `>` that ends the tag opened before `from`, quoted values skipped.
fn tag_end(b: &[u8], from: usize) -> usize {
    let mut quote = None;
    for (k, &c) in b.iter().enumerate().skip(from) {
        match (quote, c) {
            (None, b'"' | b'\'') => quote = Some(c),
            (Some(q), _) if c == q => quote = None,
            (None, b'>') => return k + 1,
            _ => {}
        }
    }
    b.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nesting_is_counted_without_recursion() {
        assert!(
            check_depth("<robot name=\"a>b\"><link name=\"l\"/><!-- <x><x> --></robot>").is_ok()
        );
        let deep = format!("{}{}", "<a>".repeat(20_000), "</a>".repeat(20_000));
        let e = check_depth(&deep).unwrap_err();
        assert!(e.contains("nest more than 64"), "{e}");
        let ok = format!("{}{}", "<a>".repeat(64), "</a>".repeat(64));
        assert!(check_depth(&ok).is_ok());
        // siblings do not add up
        assert!(check_depth(&"<a></a>".repeat(10_000)).is_ok());
        assert!(check_depth(&"<a/>".repeat(10_000)).is_ok());
    }
}
