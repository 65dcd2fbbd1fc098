//! A scratch directory per test: a fresh directory under the system's temp directory, made
//! by `tempfile` (so that no two tests or runs share one), removed when the test passes and
//! kept, with its path printed, when the test fails, so that its files can be read.

#![allow(dead_code)]

use std::ffi::OsStr;
use std::path::Path;

/// One test's scratch directory; reads as its path.
pub struct TestDir(Option<tempfile::TempDir>);

impl TestDir {
    /// A new empty directory named `batwing-<name>-<random suffix>`.
    pub fn new(name: &str) -> Self {
        let d = tempfile::Builder::new()
            .prefix(&format!("batwing-{name}-"))
            .tempdir()
            .expect("a scratch directory under the temp directory");
        Self(Some(d))
    }

    /// The directory's path.
    pub fn path(&self) -> &Path {
        self.0.as_ref().expect("present until dropped").path()
    }
}

impl std::ops::Deref for TestDir {
    type Target = Path;

    fn deref(&self) -> &Path {
        self.path()
    }
}

impl AsRef<Path> for TestDir {
    fn as_ref(&self) -> &Path {
        self.path()
    }
}

impl AsRef<OsStr> for TestDir {
    fn as_ref(&self) -> &OsStr {
        self.path().as_os_str()
    }
}

impl Drop for TestDir {
    fn drop(&mut self) {
        if std::thread::panicking() {
            if let Some(d) = self.0.take() {
                eprintln!("the failed test's files are kept in {}", d.keep().display());
            }
        }
    }
}
