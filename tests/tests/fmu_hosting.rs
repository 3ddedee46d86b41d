//! What iceoryx2 inside the FMU must not do to its host: install signal handlers, or
//! read a config file from the working directory. One test in its own binary,
//! because it changes the process's working directory.

use iceoryx2::prelude::{FilePath, SemanticString};
use quadleg_msgs::names::LegName;
use quadleg_testkit::host::Instance;
use quadleg_testkit::process::{PlantProcess, sibling_binary, unique_leg};

fn handler(signal: i32) -> libc::sighandler_t {
    // SAFETY: sigaction is plain old data; all zeros is a valid value.
    let mut old: libc::sigaction = unsafe { std::mem::zeroed() };
    assert_eq!(
        // SAFETY: a query only (no new action), into a valid out-pointer.
        unsafe { libc::sigaction(signal, std::ptr::null(), &mut old) },
        0
    );
    old.sa_sigaction
}

#[test]
fn the_fmu_leaves_signals_and_the_working_directory_alone() {
    let leg = LegName::new(&unique_leg("host")).unwrap();
    let mut plant = PlantProcess::start(&sibling_binary("quadleg-plant"), &[leg.as_str()]).unwrap();

    // A config file that, if read, would move every service under another prefix,
    // so the FMU would not find the plant.
    let dir = std::env::temp_dir().join(format!("quadleg-cwd-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("config")).unwrap();
    std::fs::write(
        dir.join("config/iceoryx2.toml"),
        "[global]\nprefix = 'bogus_'\n",
    )
    .unwrap();
    std::env::set_current_dir(&dir).unwrap();
    // The file is one iceoryx2 would accept: this test would fail if the FMU read it.
    let path = FilePath::new(
        dir.join("config/iceoryx2.toml")
            .to_str()
            .unwrap()
            .as_bytes(),
    )
    .unwrap();
    assert_eq!(
        iceoryx2::config::Config::from_file(&path)
            .unwrap()
            .global
            .prefix
            .as_bytes(),
        b"bogus_"
    );

    let before = [handler(libc::SIGINT), handler(libc::SIGTERM)];
    {
        let fmu = Instance::new("host").unwrap();
        fmu.set_integer("plant", 3).unwrap();
        fmu.set_string("leg", leg.as_str()).unwrap();
        let fmu = fmu
            .start()
            .expect("found the plant: the cwd config was not read");
        for k in 0..100 {
            fmu.do_step(f64::from(k) * 1e-3, 1e-3).unwrap();
        }
    }
    assert_eq!(
        [handler(libc::SIGINT), handler(libc::SIGTERM)],
        before,
        "no signal handler was installed"
    );
    assert_eq!(before, [libc::SIG_DFL, libc::SIG_DFL]);

    assert!(plant.signal(libc::SIGTERM).success());
    let _ = std::fs::remove_dir_all(&dir);
}
