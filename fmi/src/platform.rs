//! The platforms an FMU carries a binary for, and what each standard calls them.
//!
//! One table, so that the packager, the real-time master's loader and the tests
//! agree on every folder and file name: FMI 2.0 §2.1.1 names `linux64` and `win64`
//! and (since 2.0.4) allows the FMI 3.0 tuples for other platforms, such as
//! `aarch64-linux`; FMI 3.0 §2.5.1.1 names every platform `<arch>-<os>`.

/// A platform the FMUs ship a binary for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Platform {
    X86_64Linux,
    Aarch64Linux,
    X86_64Windows,
}

impl Platform {
    /// Every platform, the host's first on x86-64 Linux.
    pub const ALL: [Platform; 3] = [
        Platform::X86_64Linux,
        Platform::Aarch64Linux,
        Platform::X86_64Windows,
    ];

    /// The platform this code was compiled for, if the FMUs have one for it.
    pub const fn current() -> Option<Platform> {
        if cfg!(all(target_arch = "x86_64", target_os = "linux")) {
            Some(Platform::X86_64Linux)
        } else if cfg!(all(target_arch = "aarch64", target_os = "linux")) {
            Some(Platform::Aarch64Linux)
        } else if cfg!(all(target_arch = "x86_64", target_os = "windows")) {
            Some(Platform::X86_64Windows)
        } else {
            None
        }
    }

    /// The FMI 3.0 platform tuple, `binaries/<tuple>/` in an FMI 3.0 archive.
    pub const fn fmi3_folder(self) -> &'static str {
        match self {
            Platform::X86_64Linux => "x86_64-linux",
            Platform::Aarch64Linux => "aarch64-linux",
            Platform::X86_64Windows => "x86_64-windows",
        }
    }

    /// The folder under `binaries/` in an FMI 2.0 archive: the standard's own
    /// names where it has one, the FMI 3.0 tuple elsewhere (FMI 2.0.4 §2.1.1).
    pub const fn fmi2_folder(self) -> &'static str {
        match self {
            Platform::X86_64Linux => "linux64",
            Platform::Aarch64Linux => "aarch64-linux",
            Platform::X86_64Windows => "win64",
        }
    }

    /// The shared library's file extension, without the dot.
    pub const fn library_extension(self) -> &'static str {
        match self {
            Platform::X86_64Linux | Platform::Aarch64Linux => "so",
            Platform::X86_64Windows => "dll",
        }
    }

    /// The binary of model `identifier` inside an archive of FMI version `fmi`
    /// (2 or 3), relative to the archive's root.
    pub fn binary(self, fmi: u8, identifier: &str) -> String {
        let folder = match fmi {
            2 => self.fmi2_folder(),
            _ => self.fmi3_folder(),
        };
        format!(
            "binaries/{folder}/{identifier}.{}",
            self.library_extension()
        )
    }

    /// The Rust target triple the binary is built for.
    pub const fn rust_target(self) -> &'static str {
        match self {
            Platform::X86_64Linux => "x86_64-unknown-linux-gnu",
            Platform::Aarch64Linux => "aarch64-unknown-linux-gnu",
            Platform::X86_64Windows => "x86_64-pc-windows-gnu",
        }
    }

    /// The platform of a Rust target triple.
    pub fn from_rust_target(triple: &str) -> Option<Platform> {
        Self::ALL.into_iter().find(|p| p.rust_target() == triple)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_standard_names_each_platform_once() {
        for fmi in [2, 3] {
            let mut folders: Vec<String> =
                Platform::ALL.iter().map(|p| p.binary(fmi, "M")).collect();
            folders.dedup();
            assert_eq!(folders.len(), Platform::ALL.len());
        }
        assert_eq!(
            Platform::X86_64Windows.binary(2, "M"),
            "binaries/win64/M.dll"
        );
        assert_eq!(
            Platform::Aarch64Linux.binary(3, "M"),
            "binaries/aarch64-linux/M.so"
        );
    }

    #[test]
    fn this_build_knows_its_platform() {
        let here = Platform::current().expect("tests run on a platform the FMUs carry");
        assert_eq!(Platform::from_rust_target(here.rust_target()), Some(here));
    }
}
