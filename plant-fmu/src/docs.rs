//! `documentation/index.html` inside QuadLegPlant.fmu: the variables from the same
//! table as `modelDescription.xml`, and how to wire the plant to the controller.

use std::fmt::Write as _;

use quadleg_fmi::html::escape as esc;
use quadleg_fmi::{Model, Start};

use super::LegPlant;

const INTRO: &str = r#"<h1>QuadLegPlant</h1>
<p>An FMI co-simulation FMU of the 3-DOF quadruped leg studied by Shojaei,
Rahmanei and Sadati: the rigid-body dynamics of three slender links, integrated by
RK4 (<code>plant_substeps</code> steps per <code>control_period</code>) under the
joint torque <code>tau</code>, held constant over each communication step. It is
the same plant as the controller FMU's embedded mode.</p>

<h2>Wiring it to QuadLegController</h2>
<p>Set the controller's <code>plant</code> to <code>external</code> and connect
<code>QuadLegPlant.q</code> → <code>QuadLegController.q_meas</code>,
<code>QuadLegPlant.qd</code> → <code>QuadLegController.qd_meas</code> and
<code>QuadLegController.tau</code> → <code>QuadLegPlant.tau</code>. Give both FMUs
the same parameter values: the initial state is q(0) = IK(path.start +
deviation) in both. <code>QuadLegSystem.ssp</code> is this system, ready-made.</p>

<p>A communication step must be a whole multiple of <code>control_period</code>.
A master that steps the controller before the plant within a step (Gauss-Seidel)
reproduces the study's loop; a master that steps both from the same inputs
(Jacobi, libcosim) applies each torque one period late, which the study's
<code>io_delay = 1</code> reproduces.</p>
"#;

/// The page, with one table row per variable.
pub fn index_html() -> String {
    let mut s = String::from(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>QuadLegPlant</title></head><body>\n",
    );
    s.push_str(INTRO);
    s.push_str("<h2>Variables</h2>\n<table border=\"1\">\n<tr><th>name</th><th>causality</th><th>unit</th><th>start</th><th>description</th></tr>\n");
    for v in &LegPlant::info().variables {
        let unit = match &v.value {
            quadleg_fmi::Value::Real(a, _) => a.unit.unwrap_or(""),
            _ => "",
        };
        let start = match &v.start {
            Some(Start::Real(x)) => x.to_string(),
            Some(Start::Integer(x)) => x.to_string(),
            Some(Start::Boolean(x)) => x.to_string(),
            Some(Start::String(x)) => esc(x),
            None => String::new(),
        };
        let _ = writeln!(
            s,
            "<tr><td><code>{}</code></td><td>{:?}</td><td>{unit}</td><td>{start}</td><td>{}</td></tr>",
            esc(&v.name),
            v.causality,
            esc(&v.description)
        );
    }
    s.push_str("</table>\n</body></html>\n");
    s
}
