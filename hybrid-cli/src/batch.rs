//! Batch input: one input per line from a file or standard input, as `key=value` text (the
//! form of the flags), numbers separated by commas (in the keys' order), or a JSON object or
//! array; blank lines and lines starting with `#` are skipped.

use crate::stdout::say;
use serde_json::{json, Value};
use std::io::{BufRead, Read};

/// The most bytes of one batch line; a longer one is an error of that line.
const MAX_LINE: usize = 1 << 20;

/// One line of a batch: its 1-based number and its text, or why it has none.
type Line = (usize, Result<String, String>);

/// Reads the lines of `reader` one at a time, calling `each` on every line that is neither
/// blank nor a `#` comment, as it comes: a batch streams, and a line that is no UTF-8 or is
/// too long is an error of that line alone. Stops at the end of the input, at a read error
/// (returned), or when `each` says so.
fn for_each_line(
    mut reader: impl BufRead,
    mut each: impl FnMut(Line) -> bool,
) -> Result<(), String> {
    let mut buf = Vec::new();
    let mut number = 0;
    loop {
        buf.clear();
        number += 1;
        let read = (&mut reader)
            .take(MAX_LINE as u64 + 1)
            .read_until(b'\n', &mut buf)
            .map_err(|e| format!("line {number}: {e}"))?;
        if read == 0 {
            return Ok(());
        }
        let text = if buf.len() > MAX_LINE && !buf.ends_with(b"\n") {
            // the rest of the over-long line, unread
            skip_line(&mut reader).map_err(|e| format!("line {number}: {e}"))?;
            Err(format!("the line is longer than {MAX_LINE} bytes"))
        } else {
            std::str::from_utf8(&buf)
                .map(|s| s.trim().to_string())
                .map_err(|e| format!("the line is not UTF-8 text ({e})"))
        };
        if matches!(&text, Ok(t) if t.is_empty() || t.starts_with('#')) {
            continue;
        }
        if !each((number, text)) {
            return Ok(());
        }
    }
}

/// Reads up to and past the next line break.
fn skip_line(reader: &mut impl BufRead) -> std::io::Result<()> {
    loop {
        let chunk = reader.fill_buf()?;
        if chunk.is_empty() {
            return Ok(());
        }
        match chunk.iter().position(|&b| b == b'\n') {
            Some(k) => {
                reader.consume(k + 1);
                return Ok(());
            }
            None => {
                let n = chunk.len();
                reader.consume(n);
            }
        }
    }
}

/// One line as the `key=value` text the flag takes: `keys`' values given by name, or all of
/// them in order (numbers or a JSON array).
pub fn as_key_values(line: &str, keys: &[&str]) -> Result<String, String> {
    if line.contains('=') {
        return Ok(line.to_string());
    }
    let numbers: Vec<String> = if line.starts_with('{') {
        let v: Value = serde_json::from_str(line).map_err(|e| format!("not JSON: {e}"))?;
        let Value::Object(map) = v else {
            return Err("expected a JSON object".into());
        };
        let mut parts = Vec::new();
        for (k, v) in &map {
            let Some(x) = v.as_f64() else {
                return Err(format!("`{k}` is not a number"));
            };
            parts.push(format!("{k}={x:?}"));
        }
        return Ok(parts.join(","));
    } else if line.starts_with('[') {
        let v: Vec<f64> =
            serde_json::from_str(line).map_err(|e| format!("not a JSON array of numbers: {e}"))?;
        v.iter().map(|x| format!("{x:?}")).collect()
    } else {
        line.split(',').map(|s| s.trim().to_string()).collect()
    };
    if numbers.len() != keys.len() {
        return Err(format!(
            "expected {} values ({}), found {}",
            keys.len(),
            keys.join(", "),
            numbers.len()
        ));
    }
    Ok(keys
        .iter()
        .zip(&numbers)
        .map(|(k, v)| format!("{k}={v}"))
        .collect::<Vec<_>>()
        .join(","))
}

/// One line as the 12 numbers of a pose, comma separated (a JSON array of 12 numbers too).
pub fn as_pose(line: &str) -> Result<String, String> {
    if line.starts_with('[') {
        let v: Vec<f64> =
            serde_json::from_str(line).map_err(|e| format!("not a JSON array of numbers: {e}"))?;
        return Ok(v
            .iter()
            .map(|x| format!("{x:?}"))
            .collect::<Vec<_>>()
            .join(","));
    }
    Ok(line.to_string())
}

/// Runs `one` on every line of the batch `source` (`-` for standard input) as it is read,
/// printing one compact JSON line per input (`{"line": n, "error": ...}` for one that fails,
/// the good lines kept); fails when any line did. Stops reading once standard output is gone.
pub fn each_line(source: &str, one: impl Fn(&str) -> Result<Value, String>) -> Result<(), String> {
    let reader: Box<dyn BufRead> = if source == "-" {
        Box::new(std::io::stdin().lock())
    } else {
        let f = std::fs::File::open(source).map_err(|e| format!("--batch {source}: {e}"))?;
        Box::new(std::io::BufReader::new(f))
    };
    let (mut lines, mut failed) = (0, 0);
    for_each_line(reader, |(n, text)| {
        lines += 1;
        let v = text.and_then(|t| one(&t)).unwrap_or_else(|e| {
            failed += 1;
            json!({"line": n, "error": e})
        });
        say!("{}", serde_json::to_string(&v).unwrap_or_default());
        !crate::stdout::failed()
    })
    .map_err(|e| format!("--batch {source}: {e}"))?;
    if failed > 0 {
        return Err(format!(
            "{failed} of {lines} batch lines failed (see their `error`)"
        ));
    }
    Ok(())
}
