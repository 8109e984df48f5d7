//! Command-line values: `key=value` lists, poses and ranges, with messages that say what is
//! wrong and where.

use generated::hybrid::HybridParams;

/// The magnitudes the kinematics is computed in: a length, an angle or a pose entry is zero
/// or between these (its square, and products of a few, stay within `f64`; an angle keeps a
/// fraction of a turn).
pub const MAGNITUDES: (f64, f64) = (1e-100, 1e100);

/// Parses `text` as a number, naming the key it belongs to: finite, and zero or of a
/// magnitude within [`MAGNITUDES`].
fn number(key: &str, text: &str) -> Result<f64, String> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("`{key}={text}`: `{text}` is not a number"))?;
    if !v.is_finite() {
        return Err(format!("`{key}={text}`: the value must be finite"));
    }
    let (lo, hi) = MAGNITUDES;
    if v != 0.0 && !(lo..=hi).contains(&v.abs()) {
        return Err(format!(
            "`{key}={text}`: the value is outside the range the kinematics is computed in \
             (0, or a magnitude from {lo:e} to {hi:e})"
        ));
    }
    Ok(v)
}

/// `k1=v1,k2=v2,...` over the allowed keys, each value read by `value`: no key unknown or
/// given twice; returns the values in the order of `keys` (`None` where absent).
fn items<T: Clone>(
    what: &str,
    text: &str,
    keys: &[&str],
    form: &str,
    value: impl Fn(&str, &str, &str) -> Result<T, String>,
) -> Result<Vec<Option<T>>, String> {
    let mut out = vec![None; keys.len()];
    for item in text.split(',').filter(|s| !s.trim().is_empty()) {
        let Some((k, v)) = item.split_once('=') else {
            return Err(format!("{what}: `{item}` is not `{form}`"));
        };
        let k = k.trim();
        let Some(i) = keys.iter().position(|x| *x == k) else {
            return Err(format!(
                "{what}: unknown key `{k}`; the keys are {}",
                keys.join(", ")
            ));
        };
        if out[i].is_some() {
            return Err(format!("{what}: `{k}` is given twice"));
        }
        out[i] = Some(value(item, k, v)?);
    }
    Ok(out)
}

/// `k1=v1,k2=v2,...`, every value a finite number.
pub fn key_values(what: &str, text: &str, keys: &[&str]) -> Result<Vec<Option<f64>>, String> {
    items(what, text, keys, "key=value", |_, k, v| number(k, v))
}

/// All of `keys`, each exactly once.
pub fn all_keys<const N: usize>(
    what: &str,
    text: &str,
    keys: &[&str; N],
) -> Result<[f64; N], String> {
    let v = key_values(what, text, keys)?;
    let missing: Vec<&str> = keys
        .iter()
        .zip(&v)
        .filter(|(_, x)| x.is_none())
        .map(|(k, _)| *k)
        .collect();
    if !missing.is_empty() {
        return Err(format!("{what}: missing {}", missing.join(", ")));
    }
    Ok(std::array::from_fn(|i| v[i].unwrap_or(f64::NAN)))
}

/// The design: Eq. 68 with any of `L1, b2, b3x, b3z, h1, h2` replaced.
pub fn params(text: Option<&str>) -> Result<HybridParams, String> {
    let mut p = HybridParams::default();
    let Some(text) = text else {
        return Ok(p);
    };
    let v = key_values("--params", text, &generated::hybrid::Hybrid::PARAMETERS)?;
    let slots = [
        &mut p.L1, &mut p.b2, &mut p.b3x, &mut p.b3z, &mut p.h1, &mut p.h2,
    ];
    for (slot, value) in slots.into_iter().zip(v) {
        if let Some(x) = value {
            *slot = x;
        }
    }
    Ok(p)
}

/// Twelve numbers, the first three rows of a pose row by row.
pub fn pose(text: &str) -> Result<dh_runtime::nalgebra::Matrix4<f64>, String> {
    let items: Vec<&str> = text.split(',').collect();
    if items.len() != 12 {
        return Err(format!(
            "--pose: expected 12 numbers (r11,r12,r13,px,r21,...,pz), found {}",
            items.len()
        ));
    }
    let mut m = dh_runtime::nalgebra::Matrix4::identity();
    for (k, item) in items.iter().enumerate() {
        m[(k / 4, k % 4)] = number(&format!("entry {}", k + 1), item)?;
    }
    Ok(m)
}

/// `name=lo:hi,...` over the allowed keys (each at most once).
pub fn ranges(what: &str, text: &str, keys: &[&str]) -> Result<Vec<Option<(f64, f64)>>, String> {
    items(what, text, keys, "name=lo:hi", |item, k, v| {
        let Some((lo, hi)) = v.split_once(':') else {
            return Err(format!("{what}: `{item}` is not `name=lo:hi`"));
        };
        let (lo, hi) = (number(k, lo)?, number(k, hi)?);
        if lo > hi {
            return Err(format!("{what}: `{item}`: the lower end exceeds the upper"));
        }
        Ok((lo, hi))
    })
}

/// Limits for the actives (unlimited where not given).
pub fn limits(text: Option<&str>) -> Result<Option<[(f64, f64); 6]>, String> {
    let Some(text) = text else {
        return Ok(None);
    };
    let v = ranges("--limits", text, &generated::hybrid::Hybrid::ACTIVE)?;
    Ok(Some(std::array::from_fn(|i| {
        v[i].unwrap_or((f64::NEG_INFINITY, f64::INFINITY))
    })))
}
