//! Where per-dive results (results.json, the gallery) are written.

use std::path::{Path, PathBuf};

use crate::settings_store::project_dirs;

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
}

#[cfg(test)]
mod tests {
    use super::*;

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
