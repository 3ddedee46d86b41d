//! `quadleg-leg`: the nominal leg's model, asked from outside Rust.
//!
//! - `quadleg-leg terms` reads `{"q": [[θ1, θ2, θ3], …]}` on stdin and prints, for
//!   each q, the foot position FK(q), the mass matrix M(q) (rows) and the gravity
//!   torques G(q), as JSON with every double written to round-trip exactly. The
//!   URDF's tests compare Pinocchio against these: the reference is this code,
//!   not a re-implementation of it.
//! - `quadleg-leg urdf` prints the leg as a URDF (`urdf/quadleg_leg.urdf`).

use std::io::Read;
use std::process::ExitCode;

use quadleg_leg::dynamics::{gravity, mass_matrix};
use quadleg_leg::kinematics::fk;
use quadleg_leg::{Leg, Vec3};
use serde::{Deserialize, Serialize};

const USAGE: &str = "usage: quadleg-leg terms < {\"q\": [[q1, q2, q3], ...]}
       quadleg-leg urdf";

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Request {
    q: Vec<[f64; 3]>,
}

#[derive(Serialize)]
struct Terms {
    q: [f64; 3],
    fk: [f64; 3],
    /// M(q), row by row.
    m: [[f64; 3]; 3],
    g: [f64; 3],
}

#[derive(Serialize)]
struct Reply {
    /// The leg these terms are of, gravity included.
    leg: Leg,
    terms: Vec<Terms>,
}

fn terms(leg: &Leg, q: [f64; 3]) -> Terms {
    let v = Vec3::from(q);
    let m = mass_matrix(leg, &v);
    Terms {
        q,
        fk: fk(leg, &v).into(),
        m: std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)])),
        g: gravity(leg, &v).into(),
    }
}

fn run(command: &str) -> Result<String, String> {
    let leg = Leg::default();
    match command {
        "urdf" => Ok(quadleg_gen::urdf::urdf(&leg)),
        "terms" => {
            let mut input = String::new();
            std::io::stdin()
                .read_to_string(&mut input)
                .map_err(|e| format!("cannot read stdin: {e}"))?;
            let request: Request =
                serde_json::from_str(&input).map_err(|e| format!("stdin: {e}"))?;
            if let Some(q) = request.q.iter().find(|q| !q.iter().all(|a| a.is_finite())) {
                return Err(format!("q {q:?} is not finite"));
            }
            let reply = Reply {
                leg,
                terms: request.q.into_iter().map(|q| terms(&leg, q)).collect(),
            };
            serde_json::to_string(&reply)
                .map(|s| s + "\n")
                .map_err(|e| e.to_string())
        }
        other => Err(format!("unknown command `{other}`\n{USAGE}")),
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [command] = args.as_slice() else {
        eprintln!("{USAGE}");
        return ExitCode::FAILURE;
    };
    match run(command) {
        Ok(out) => {
            print!("{out}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("quadleg-leg: error: {e}");
            ExitCode::FAILURE
        }
    }
}
