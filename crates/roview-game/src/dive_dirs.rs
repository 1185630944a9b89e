//! Where per-dive results (results.json, the gallery) are written.

use std::path::{Path, PathBuf};

use crate::settings_store::project_dirs;

/// The platform's data folder for the game (dives, the trainee's
/// record); `None` when the system has no home directory.
pub fn data_dir() -> Option<PathBuf> {
    project_dirs().map(|dirs| dirs.data_dir().to_path_buf())
}

/// The folder of per-dive folders, `<data dir>/dives`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DiveDirs {
    root: PathBuf,
}

impl DiveDirs {
    /// The platform's data location, `<data dir>/dives`; `None` when the
    /// system has no home directory.
    pub fn default_location() -> Option<DiveDirs> {
        project_dirs().map(|dirs| Self::at(dirs.data_dir().join("dives")))
    }

    /// Dives under this folder (tests, `--data PATH`).
    pub fn at(root: impl Into<PathBuf>) -> DiveDirs {
        Self { root: root.into() }
    }

    /// The folder holding every dive.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// The folder of the dive stamped `stamp` (e.g. "2025-06-01T14-03-22").
    /// Path separators and a leading dot in the stamp become `_`, so a
    /// stamp can never point outside the root; an empty stamp becomes
    /// "dive". The folder is not created.
    pub fn dive_dir(&self, stamp: &str) -> PathBuf {
        let mut safe: String = stamp
            .chars()
            .map(|c| match c {
                '/' | '\\' | ':' | '\0' => '_',
                c => c,
            })
            .collect();
        if safe.starts_with('.') {
            safe.replace_range(0..1, "_");
        }
        if safe.is_empty() {
            safe.push_str("dive");
        }
        self.root.join(safe)
    }

    /// As [`DiveDirs::dive_dir`], with `-2`, `-3`, … appended while a
    /// folder of that name exists: two dives started in the same second
    /// (a quick restart) keep both records. Bounded at 1000 tries.
    pub fn new_dive_dir(&self, stamp: &str) -> PathBuf {
        let first = self.dive_dir(stamp);
        if !first.exists() {
            return first;
        }
        let name = first
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        (2..1000)
            .map(|n| self.root.join(format!("{name}-{n}")))
            .find(|p| !p.exists())
            .unwrap_or(first)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A second dive in the same second gets its own folder.
    #[test]
    fn a_dive_stamped_like_an_existing_one_gets_a_new_folder() {
        let root = tempfile::tempdir().unwrap();
        let dirs = DiveDirs::at(root.path());
        let a = dirs.new_dive_dir("100-tug");
        std::fs::create_dir_all(&a).unwrap();
        let b = dirs.new_dive_dir("100-tug");
        assert_ne!(a, b);
        assert_eq!(b, root.path().join("100-tug-2"));
    }

    #[test]
    fn dive_dir_is_under_the_root() {
        let dirs = DiveDirs::at("/data/dives");
        assert_eq!(
            dirs.dive_dir("2025-06-01T14-03-22"),
            PathBuf::from("/data/dives/2025-06-01T14-03-22")
        );
    }

    #[test]
    fn stamps_cannot_escape_the_root() {
        let dirs = DiveDirs::at("/data/dives");
        for stamp in ["../../etc", "a/b", "..", "", "c:\\x"] {
            let d = dirs.dive_dir(stamp);
            assert_eq!(
                d.parent(),
                Some(Path::new("/data/dives")),
                "{stamp:?} → {d:?}"
            );
            assert!(!d.ends_with(".."), "{stamp:?} → {d:?}");
        }
    }

    #[test]
    fn default_location_ends_in_dives() {
        // Absent on a system without a home directory; when present, it is
        // the dives folder.
        if let Some(d) = DiveDirs::default_location() {
            assert!(d.root().ends_with("dives"));
        }
    }
}
