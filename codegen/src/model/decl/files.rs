//! The files a declaration names (a URDF file), read through a loader the front end gives.
//!
//! A build step and a proc-macro run with the user's rights on text that may come from a
//! dependency, so a declaration reads only inside one folder (the declaring crate's, or the
//! model's): a relative path, resolving (`..` and links followed) to a regular file in that
//! folder, of at most [`MAX_FILE`] bytes counted while it is read. A FIFO, a device or a
//! folder is refused before it is opened.

use std::cell::RefCell;
use std::io::Read;
use std::path::{Component, Path, PathBuf};

/// The most bytes read of a file a declaration names.
pub const MAX_FILE: u64 = 16 << 20;

/// Reads a file a declaration names (a URDF file), by the name written in the declaration.
pub type FileLoader<'a> = &'a dyn Fn(&str) -> Result<String, String>;

/// Reads the regular file `path` as UTF-8, at most `cap` bytes (counted while reading, so a
/// file that grows or reports no length is bounded too).
pub fn read_regular_file(path: &Path, cap: u64) -> Result<String, String> {
    let shown = path.display();
    let meta = std::fs::metadata(path).map_err(|e| format!("{shown}: {e}"))?;
    if !meta.is_file() {
        return Err(format!(
            "{shown} is not a regular file ({}); only regular files are read",
            kind_of(&meta)
        ));
    }
    let file = std::fs::File::open(path).map_err(|e| format!("{shown}: {e}"))?;
    // the file opened is the one checked (not one swapped in since)
    match file.metadata() {
        Ok(m) if m.is_file() => {}
        _ => {
            return Err(format!(
                "{shown} is not a regular file; only regular files are read"
            ))
        }
    }
    let mut bytes = Vec::new();
    file.take(cap.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| format!("{shown}: {e}"))?;
    if bytes.len() as u64 > cap {
        return Err(format!(
            "{shown} is longer than {cap} bytes; at most that many are read"
        ));
    }
    String::from_utf8(bytes).map_err(|e| format!("{shown} is not UTF-8 text ({e})"))
}

/// What kind of file `meta` describes, for an error.
fn kind_of(meta: &std::fs::Metadata) -> &'static str {
    if meta.is_dir() {
        return "a folder";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        let t = meta.file_type();
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_char_device() || t.is_block_device() {
            return "a device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "not a regular file"
}

/// The path that `name` (as a declaration writes it, relative to `base`) names inside `root`,
/// or why it is not one: absolute, or resolving (through `..` or a link) outside `root`.
pub fn inside(base: &Path, root: &Path, name: &str) -> Result<PathBuf, String> {
    let relative = Path::new(name);
    let absolute = relative
        .components()
        .any(|c| matches!(c, Component::RootDir | Component::Prefix(_)));
    if name.is_empty() || relative.is_absolute() || absolute {
        return Err(format!(
            "`{name}` is not a relative path: a declaration reads only files inside {}",
            root.display()
        ));
    }
    let path = base.join(relative);
    let (Ok(real_root), Ok(real)) = (root.canonicalize(), path.canonicalize()) else {
        return Err(format!("{}: no such file", path.display()));
    };
    if !real.starts_with(&real_root) {
        return Err(format!(
            "`{name}` leads outside {} (to {}); a declaration reads only files inside it",
            root.display(),
            real.display()
        ));
    }
    Ok(real)
}

/// A folder a declaration reads its files in, remembering each file read (a build step
/// reruns when one changes, a macro includes each).
pub struct Folder {
    base: PathBuf,
    root: PathBuf,
    read: RefCell<Vec<PathBuf>>,
}

impl Folder {
    /// Files named relative to `base`, read only inside `root` (a folder holding `base`).
    pub fn new(base: impl Into<PathBuf>, root: impl Into<PathBuf>) -> Folder {
        Folder {
            base: base.into(),
            root: root.into(),
            read: RefCell::new(Vec::new()),
        }
    }

    /// Reads `name` inside the folder (see the module docs).
    pub fn read(&self, name: &str) -> Result<String, String> {
        let path = inside(&self.base, &self.root, name)?;
        let text = read_regular_file(&path, MAX_FILE)?;
        self.read.borrow_mut().push(path);
        Ok(text)
    }

    /// The files read so far, in order.
    pub fn files_read(&self) -> Vec<PathBuf> {
        self.read.borrow().clone()
    }
}

/// A loader that reads files named relative to `dir`, inside it (see [`Folder`]).
pub fn read_relative_to(dir: &Path) -> impl Fn(&str) -> Result<String, String> + '_ {
    move |name: &str| {
        let path = inside(dir, dir, name)?;
        read_regular_file(&path, MAX_FILE)
    }
}
