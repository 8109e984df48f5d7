//! Batch input: one input per line from a file or standard input, as `key=value` text (the
//! form of the flags), numbers separated by commas (in the keys' order), or a JSON object or
//! array; blank lines and lines starting with `#` are skipped.

use crate::stdout::say;
use serde_json::{json, Value};
use std::io::BufRead;

/// The lines of `source` (`-` for standard input), each with its 1-based number.
pub fn lines(source: &str) -> Result<Vec<(usize, String)>, String> {
    let reader: Box<dyn BufRead> = if source == "-" {
        Box::new(std::io::stdin().lock())
    } else {
        let f = std::fs::File::open(source).map_err(|e| format!("--batch {source}: {e}"))?;
        Box::new(std::io::BufReader::new(f))
    };
    let mut out = Vec::new();
    for (k, line) in reader.lines().enumerate() {
        let line = line.map_err(|e| format!("--batch {source}: line {}: {e}", k + 1))?;
        let t = line.trim();
        if !(t.is_empty() || t.starts_with('#')) {
            out.push((k + 1, t.to_string()));
        }
    }
    Ok(out)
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

/// Runs `one` on every line of the batch `source`, printing one compact JSON line per input
/// (`{"line": n, "error": ...}` for one that fails); fails when any line did.
pub fn each_line(source: &str, one: impl Fn(&str) -> Result<Value, String>) -> Result<(), String> {
    let lines = lines(source)?;
    let mut failed = 0;
    for (n, line) in &lines {
        let v = one(line).unwrap_or_else(|e| {
            failed += 1;
            json!({"line": n, "error": e})
        });
        say!("{}", serde_json::to_string(&v).unwrap_or_default());
    }
    if failed > 0 {
        return Err(format!(
            "{failed} of {} batch lines failed (see their `error`)",
            lines.len()
        ));
    }
    Ok(())
}
