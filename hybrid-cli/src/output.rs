//! Writing result files all or nothing: everything goes to a staging folder inside the
//! output folder and is moved into place only when every file is complete.

use std::path::{Path, PathBuf};

/// A staging folder inside an output folder and the names staged in it.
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

    /// How many files are staged.
    pub fn len(&self) -> usize {
        self.files.len()
    }

    /// Writes `contents` to the staging path of `name`.
    pub fn write(&mut self, name: &str, contents: &[u8]) -> Result<(), String> {
        let p = self.path(name);
        std::fs::write(&p, contents).map_err(|e| format!("cannot write {name}: {e}"))
    }

    /// Moves every file into the output folder; returns their final paths. All or nothing:
    /// a name the folder blocks (a folder of that name) is refused before anything moves, and
    /// should a move still fail, the files moved before it go back and the files they replaced
    /// are restored.
    pub fn commit(self) -> Result<Vec<PathBuf>, String> {
        for f in &self.files {
            let to = self.dir.join(f);
            if to.is_dir() {
                return Err(format!(
                    "cannot write {}: a folder of that name is in the way; nothing was written",
                    to.display()
                ));
            }
        }
        let previous = self.staging.join(".previous");
        std::fs::create_dir_all(&previous)
            .map_err(|e| format!("cannot write into {}: {e}", self.staging.display()))?;
        let mut moved: Vec<(&String, bool)> = Vec::new();
        for f in &self.files {
            let to = self.dir.join(f);
            let replaced = to.exists();
            let step = (|| {
                if replaced {
                    std::fs::rename(&to, previous.join(f))?;
                }
                std::fs::rename(self.staging.join(f), &to).inspect_err(|_| {
                    if replaced {
                        let _ = std::fs::rename(previous.join(f), &to);
                    }
                })
            })();
            if let Err(e) = step {
                for (g, had) in moved.iter().rev() {
                    let back = self.dir.join(g);
                    let _ = std::fs::rename(&back, self.staging.join(g));
                    if *had {
                        let _ = std::fs::rename(previous.join(g), &back);
                    }
                }
                return Err(format!(
                    "cannot move {f} into {}: {e}; nothing was written",
                    self.dir.display()
                ));
            }
            moved.push((f, replaced));
        }
        let out = self.files.iter().map(|f| self.dir.join(f)).collect();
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
