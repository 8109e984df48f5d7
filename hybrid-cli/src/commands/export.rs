//! `hybrid urdf` and `hybrid mjcf`: any model file's chain as URDF or MJCF.

use crate::stdout::say;

/// The arguments of `hybrid urdf`.
#[derive(clap::Args)]
pub struct UrdfArgs {
    /// The model file (`.dh`; a URDF file it names is read beside it).
    pub model: std::path::PathBuf,
    /// The chain to write, where the file declares several (the first by default).
    #[arg(long)]
    pub chain: Option<String>,
    /// Write here instead of standard output (the folder is created).
    #[arg(long)]
    pub out: Option<std::path::PathBuf>,
}

/// The arguments of `hybrid mjcf`.
#[derive(clap::Args)]
pub struct MjcfArgs {
    /// The model file (`.dh`; a URDF file it names is read beside it); the article's
    /// manipulator when none is given.
    pub model: Option<std::path::PathBuf>,
    /// The chain to write, where the file declares several (the first by default).
    #[arg(long)]
    pub chain: Option<String>,
    /// Write here instead of standard output (the folder is created).
    #[arg(long)]
    pub out: Option<std::path::PathBuf>,
}

/// Runs `hybrid urdf`.
pub fn urdf(args: UrdfArgs) -> Result<(), String> {
    export(
        Some(&args.model),
        args.chain.as_deref(),
        args.out.as_deref(),
        codegen::description::urdf::chain_urdf,
    )
}

/// Runs `hybrid mjcf`.
pub fn mjcf(args: MjcfArgs) -> Result<(), String> {
    export(
        args.model.as_deref(),
        args.chain.as_deref(),
        args.out.as_deref(),
        |d| codegen::description::mjcf::chain_mjcf(d, 100.0, 1e3),
    )
}

/// `hybrid urdf MODEL` / `hybrid mjcf MODEL`: the chain written by `write`.
fn export(
    model: Option<&std::path::Path>,
    chain: Option<&str>,
    out: Option<&std::path::Path>,
    write: impl Fn(&codegen::model::ChainDecl) -> Result<String, String>,
) -> Result<(), String> {
    // the article's manipulator, as the build step compiled it, when no file is named
    const HYBRID: &str = include_str!("../../../generated/models/hybrid.dh");
    let (src, model) = match model {
        Some(m) => (
            std::fs::read_to_string(m).map_err(|e| format!("{}: {e}", m.display()))?,
            m,
        ),
        None => (HYBRID.to_string(), std::path::Path::new("hybrid.dh")),
    };
    let dir = model.parent().unwrap_or(std::path::Path::new("."));
    let load = codegen::model::read_relative_to(dir);
    let decl = codegen::model::parse_declaration_with(&src, &load)
        .map_err(|e| format!("{}:{}:{}: {}", model.display(), e.line, e.column, e.message))?;
    let names: Vec<&str> = decl.chains.iter().map(|c| c.name.value.as_str()).collect();
    let chosen = match chain {
        None => decl.chains.first(),
        Some(n) => decl.chains.iter().find(|c| c.name.value == n),
    }
    .ok_or_else(|| {
        format!(
            "{} declares no chain `{}`; its chains are {}",
            model.display(),
            chain.unwrap_or(""),
            names.join(", ")
        )
    })?;
    let text = write(chosen).map_err(|e| format!("chain `{}`: {e}", chosen.name.value))?;
    match out {
        None => {
            say!("{}", text.trim_end());
            Ok(())
        }
        Some(path) => {
            if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
                std::fs::create_dir_all(parent)
                    .map_err(|e| format!("{}: {e}", parent.display()))?;
            }
            std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
        }
    }
}
