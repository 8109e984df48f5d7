//! Writing result files all or nothing: everything goes to a staging folder inside the
//! output folder and is moved into place only when every file is complete.

use std::path::{Path, PathBuf};

pub struct Staging {
    dir: PathBuf,
    staging: PathBuf,
    files: Vec<String>,
}

impl Staging {
    /// Creates the output folder (if needed) and a staging folder in it.
    pub fn new(dir: &Path) -> Result<Staging, String> {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create the output folder {}: {e}", dir.display()))?;
        let staging = dir.join(format!(".hybrid-staging-{}", std::process::id()));
        std::fs::create_dir_all(&staging)
            .map_err(|e| format!("cannot write into the output folder {}: {e}", dir.display()))?;
        Ok(Staging {
            dir: dir.to_path_buf(),
            staging,
            files: Vec::new(),
        })
    }

    /// The staging path of `name`, recorded for [`Staging::commit`].
    pub fn path(&mut self, name: &str) -> PathBuf {
        self.files.push(name.to_string());
        self.staging.join(name)
    }

    pub fn write(&mut self, name: &str, contents: &[u8]) -> Result<(), String> {
        let p = self.path(name);
        std::fs::write(&p, contents).map_err(|e| format!("cannot write {name}: {e}"))
    }

    /// Moves every file into the output folder; returns their final paths.
    pub fn commit(self) -> Result<Vec<PathBuf>, String> {
        let mut out = Vec::new();
        for f in &self.files {
            let to = self.dir.join(f);
            std::fs::rename(self.staging.join(f), &to)
                .map_err(|e| format!("cannot move {f} into {}: {e}", self.dir.display()))?;
            out.push(to);
        }
        let _ = std::fs::remove_dir_all(&self.staging);
        Ok(out)
    }
}

impl Drop for Staging {
    /// An abandoned staging folder (an error before `commit`) leaves nothing behind.
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.staging);
    }
}
