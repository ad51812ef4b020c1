//! Where commands may write. Every option that writes is named as an output (`--out`,
//! `--save-…`); each is checked here after the inputs are read and before any work starts, so
//! that a refusal costs nothing:
//! - an existing file is not overwritten, nor a non-empty folder written into, without `--force`
//!   (a mistyped input path must not destroy the input);
//! - nothing is written into the shipped assets (`env/assets/`, embedded by the next build)
//!   except by the commands whose job that is (`calibrate`, `assets`; `scripts/ship-models`
//!   copies the models in).
use std::path::{Path, PathBuf};

/// The repository's shipped assets, as this binary was built from them.
fn assets_dir() -> Option<PathBuf> {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../env/assets")).canonicalize().ok()
}

/// `path` made absolute through its deepest existing ancestor (the rest may not exist yet).
fn resolved(path: &Path) -> PathBuf {
    let abs = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let mut existing = abs.as_path();
    let mut rest = Vec::new();
    while !existing.exists() {
        match (existing.parent(), existing.file_name()) {
            (Some(parent), Some(name)) => {
                rest.push(name.to_owned());
                existing = parent;
            }
            _ => break,
        }
    }
    let mut out = existing.canonicalize().unwrap_or_else(|_| existing.to_path_buf());
    out.extend(rest.iter().rev());
    out
}

/// What a command may do with its outputs.
#[derive(Clone, Copy, Debug)]
pub struct Policy {
    /// `--force`: replace existing outputs.
    pub force: bool,
    /// The command's job is to write the shipped assets.
    pub into_assets: bool,
}

impl Policy {
    /// An ordinary command: outputs anywhere but the shipped assets, replaced only with `--force`.
    pub fn new(force: bool) -> Self {
        Policy { force, into_assets: false }
    }

    fn check_place(&self, option: &str, path: &Path) -> Result<(), String> {
        if !self.into_assets
            && let Some(assets) = assets_dir()
            && resolved(path).starts_with(&assets)
        {
            return Err(format!(
                "{option} {}: that is inside the shipped assets ({}), which only `synergrasp calibrate`, `synergrasp assets` and scripts/ship-models write; choose another path",
                path.display(),
                assets.display()
            ));
        }
        Ok(())
    }

    /// A file the command will write.
    pub fn file(&self, option: &str, path: &Path) -> Result<(), String> {
        self.check_place(option, path)?;
        if path.is_dir() {
            return Err(format!("{option} {}: is a folder; it names a file to write", path.display()));
        }
        if path.exists() && !self.force {
            return Err(format!("{option} {}: the file exists; pass --force to overwrite it", path.display()));
        }
        Ok(())
    }

    /// A folder the command will write files into (created if missing).
    pub fn folder(&self, option: &str, path: &Path) -> Result<(), String> {
        self.check_place(option, path)?;
        if path.exists() && !path.is_dir() {
            return Err(format!("{option} {}: is a file; it names a folder to write into", path.display()));
        }
        let non_empty = path.is_dir() && std::fs::read_dir(path).map(|mut d| d.next().is_some()).unwrap_or(false);
        if non_empty && !self.force {
            return Err(format!("{option} {}: the folder is not empty; pass --force to write into it (files of the same names are replaced)", path.display()));
        }
        Ok(())
    }

    /// An optional file.
    pub fn maybe_file(&self, option: &str, path: Option<&PathBuf>) -> Result<(), String> {
        path.map_or(Ok(()), |p| self.file(option, p))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("synergrasp-output-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn existing_files_and_full_folders_need_force() {
        let d = temp("force");
        let f = d.join("a.json");
        assert!(Policy::new(false).file("--out", &f).is_ok(), "a new file");
        std::fs::write(&f, "{}").unwrap();
        let e = Policy::new(false).file("--out", &f).unwrap_err();
        assert!(e.contains("--force") && e.contains("a.json"), "{e}");
        assert!(Policy::new(true).file("--out", &f).is_ok());
        assert!(Policy::new(false).folder("--out", &d.join("new")).is_ok(), "a new folder");
        assert!(Policy::new(false).folder("--out", &d).unwrap_err().contains("not empty"));
        assert!(Policy::new(true).folder("--out", &d).is_ok());
        assert!(Policy::new(true).file("--out", &d).unwrap_err().contains("is a folder"));
        assert!(Policy::new(true).folder("--out", &f).unwrap_err().contains("is a file"));
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn the_shipped_assets_are_refused_unless_it_is_the_commands_job() {
        let shipped = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../env/assets/models/dynamic.safetensors"));
        assert!(shipped.exists());
        let e = Policy::new(true).file("--save-static-model", shipped).unwrap_err();
        assert!(e.contains("shipped assets"), "{e}");
        // also through a relative path with `..` and a file that does not exist yet
        let new = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../cli/../env/assets/new/x.json"));
        assert!(Policy::new(true).file("--out", new).is_err());
        assert!(Policy::new(true).folder("--out", &shipped.parent().unwrap().join("..")).is_err());
        let job = Policy { force: true, into_assets: true };
        assert!(job.file("--out", shipped).is_ok());
    }
}
