//! A folder of outputs written whole (`afford figures`): staged beside its target, renamed into
//! place once complete.

use super::OutputError;
use super::{check_output_dir, folder_of};
use std::path::{Path, PathBuf};

/// A folder of outputs written whole: staged in a temporary folder beside its target (in the
/// nearest existing ancestor), and only once complete renamed into place. Dropped before
/// [`StagedFolder::commit`], it removes the staging folder, so a failed run leaves nothing.
#[derive(Debug)]
pub struct StagedFolder {
    target: PathBuf,
    staging: PathBuf,
    committed: bool,
}

impl StagedFolder {
    /// Stage `target` (checked first by [`check_output_dir`]).
    pub fn new(target: &Path) -> Result<StagedFolder, OutputError> {
        check_output_dir(target)?;
        let mut beside = folder_of(target);
        while !beside.is_dir() {
            beside = folder_of(beside);
        }
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "figures".to_owned());
        let staging = beside.join(format!(".tmp.{name}.{}", std::process::id()));
        std::fs::create_dir(&staging).map_err(|error| OutputError::Write {
            path: staging.display().to_string(),
            error,
        })?;
        Ok(StagedFolder {
            target: target.to_path_buf(),
            staging,
            committed: false,
        })
    }

    /// The folder to write into.
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// Put the staged folder in place: renamed whole to a new or empty target; into a target
    /// that holds files already, each staged entry renamed over its namesake (a folder swapped
    /// with the old one, which is then removed), the target's other files left as they were.
    pub fn commit(mut self) -> Result<(), OutputError> {
        let failed = |path: &Path, error: std::io::Error| OutputError::Write {
            path: path.display().to_string(),
            error,
        };
        let empty = |dir: &Path| std::fs::read_dir(dir).map(|mut d| d.next().is_none());
        if self.target.is_dir() && empty(&self.target).map_err(|e| failed(&self.target, e))? {
            std::fs::remove_dir(&self.target).map_err(|e| failed(&self.target, e))?;
        }
        if !self.target.exists() {
            std::fs::create_dir_all(folder_of(&self.target))
                .map_err(|e| failed(&self.target, e))?;
            std::fs::rename(&self.staging, &self.target).map_err(|e| failed(&self.target, e))?;
        } else {
            let entries = std::fs::read_dir(&self.staging).map_err(|e| failed(&self.staging, e))?;
            for entry in entries {
                let entry = entry.map_err(|e| failed(&self.staging, e))?;
                let into = self.target.join(entry.file_name());
                if into.is_dir() {
                    let old = self.staging.join(format!(".old.{}", std::process::id()));
                    std::fs::rename(&into, &old).map_err(|e| failed(&into, e))?;
                    std::fs::rename(entry.path(), &into).map_err(|e| failed(&into, e))?;
                    std::fs::remove_dir_all(&old).map_err(|e| failed(&old, e))?;
                } else {
                    std::fs::rename(entry.path(), &into).map_err(|e| failed(&into, e))?;
                }
            }
            std::fs::remove_dir_all(&self.staging).map_err(|e| failed(&self.staging, e))?;
        }
        self.committed = true;
        Ok(())
    }
}

impl Drop for StagedFolder {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_staged_folder_is_in_place_only_once_committed() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("new").join("figures");
        let staged = StagedFolder::new(&target).unwrap();
        std::fs::write(staged.path().join("report.md"), "x").unwrap();
        drop(staged);
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
        let staged = StagedFolder::new(&target).unwrap();
        std::fs::create_dir(staged.path().join("trials")).unwrap();
        std::fs::write(staged.path().join("report.md"), "x").unwrap();
        staged.commit().unwrap();
        assert_eq!(std::fs::read(target.join("report.md")).unwrap(), b"x");
        // Into a folder holding files: the staged ones replace their namesakes, others stay.
        std::fs::write(target.join("notes.txt"), "mine").unwrap();
        std::fs::write(target.join("trials").join("old.txt"), "old").unwrap();
        let staged = StagedFolder::new(&target).unwrap();
        std::fs::create_dir(staged.path().join("trials")).unwrap();
        std::fs::write(staged.path().join("report.md"), "y").unwrap();
        staged.commit().unwrap();
        assert_eq!(std::fs::read(target.join("report.md")).unwrap(), b"y");
        assert!(target.join("notes.txt").exists());
        assert!(!target.join("trials").join("old.txt").exists());
        let names: Vec<_> = std::fs::read_dir(dir.path().join("new")).unwrap().collect();
        assert_eq!(names.len(), 1, "only the target is left beside it");
    }
}
