//! The files a declaration names (a URDF file), read through a loader the front end gives.

use super::limits;

/// Reads a file a declaration names (a URDF file), by the name written in the declaration.
pub type FileLoader<'a> = &'a dyn Fn(&str) -> Result<String, String>;

/// Reads files relative to the current directory.
pub fn read_relative_to(dir: &std::path::Path) -> impl Fn(&str) -> Result<String, String> + '_ {
    move |name: &str| {
        let path = dir.join(name);
        let meta = std::fs::metadata(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        if meta.len() > limits::MAX_SOURCE as u64 * 16 {
            return Err(format!(
                "{} is {} bytes long; at most {} are read",
                path.display(),
                meta.len(),
                limits::MAX_SOURCE * 16
            ));
        }
        std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))
    }
}
