//! `documentation/index.html` inside the .fmu: the variables from the same table as
//! `modelDescription.xml`, their semantics, and how to import the FMU into Simulink.

use std::fmt::Write as _;

use quadleg_fmi::html::escape as esc;
use quadleg_fmi::{Causality, Model, Start, Value};

use super::LegController;

const INTRO: &str = r#"<h1>QuadLegController</h1>
<p>An FMI 2.0 co-simulation FMU of the three trajectory-tracking controllers for a
3-DOF quadruped leg studied by Shojaei, Rahmanei and Sadati: sliding mode control
(SMC), transpose Jacobian (TJ) and adaptive transpose Jacobian (ATJ). The foot
follows a semi-elliptical step of 3 s. All units are SI; display units (mm, deg)
are declared for convenience.</p>

<h2>Two ways to run it</h2>
<ul>
<li><b>plant = embedded</b> (default): the leg's RK4 plant runs inside the FMU. No
inputs are needed; simulating from 0 to 3 s with a communication step of 1 ms (or
any whole multiple of <code>control_period</code>) runs the paper's closed loop.
<code>rmse</code>, <code>rmse_norm</code> and <code>energy</code> at t = 3 s are the
paper's evaluation criteria.</li>
<li><b>plant = external</b>: the FMU is a pure controller. Connect
<code>q_meas</code> and <code>qd_meas</code> to your plant's joint angles and rates,
and <code>tau</code> to its joint torques.</li>
</ul>

<h2>Timing</h2>
<p>The controller runs every <code>control_period</code> T (1 ms) with zero-order
hold; a communication step must be a whole multiple of T. At each tick
t<sub>k</sub> = kT after the start time it reads the joint state, computes the
torque τ<sub>k</sub> and holds it until t<sub>k+1</sub>.</p>
<ul>
<li>Embedded: after a step ending at t, <code>q</code>, <code>qd</code>,
<code>p</code>, <code>p_d</code> and <code>e</code> are the state at t;
<code>tau</code>, <code>Kp</code> and <code>Kd</code> are those held over the last
control period before t; <code>rmse</code> and <code>energy</code> cover [0, t].</li>
<li>External: a step from t<sub>k</sub> computes τ<sub>k</sub> from the
<code>q_meas</code> and <code>qd_meas</code> set <i>before</i> the step (the
measurement at t<sub>k</sub>). After the step, <code>tau</code> is τ<sub>k</sub>, to be
applied by the plant over [t<sub>k</sub>, t<sub>k+1</sub>]; <code>q</code>,
<code>p</code>, <code>p_d</code> and <code>e</code> describe that measurement, and
<code>rmse</code> and <code>energy</code> cover the measurements up to
t<sub>k</sub>. A step of n periods runs n ticks on the same held measurement.</li>
</ul>
<p>To reproduce the embedded loop exactly with an external plant, step with
h = T and, each step: set <code>q_meas</code>, <code>qd_meas</code> to the plant's
state at t<sub>k</sub>; call doStep(t<sub>k</sub>, T); read <code>tau</code>;
integrate the plant from t<sub>k</sub> to t<sub>k+1</sub> with that torque held
(10 RK4 substeps for bit-identical results).</p>

<h2>Importing into Simulink</h2>
<ol>
<li>Add an <b>FMU Import</b> block (Simulink Extras / FMU Import, or type "FMU" in
the library browser) and select <code>QuadLegController.fmu</code>. It imports as a
co-simulation FMU. The archive carries binaries for Windows x86-64
(<code>win64</code>), Linux x86-64 (<code>linux64</code>) and Linux aarch64
(<code>aarch64-linux</code>); Simulink loads its own platform's.</li>
<li>On the <b>Parameters</b> tab choose <code>controller</code> (SMC, TJ, ATJ) and
<code>plant</code> (embedded, external, shm) from their drop-down lists (both are
Enumerations); every other parameter has the paper's default.</li>
<li>Set the block's sample time (or the model's fixed step) to 0.001 s or a whole
multiple of <code>control_period</code>, and the stop time to at most
<code>path.duration</code> if you use the default path.</li>
<li>With plant = external, wire your plant's joint angles and rates into
<code>q_meas</code> and <code>qd_meas</code> and its torque inputs from
<code>tau</code>.</li>
<li>Operating points and Fast Restart work: the FMU can get, set and serialize its
state.</li>
</ol>

<h2>Errors</h2>
<p>Every error is reported through the logger under the category
<code>logStatusError</code>, with the function and what was wrong: an unknown value
reference, a NaN or out-of-range value, an illegal call sequence, a step that does
not continue from the last communication point, passes the stop time or needs
more than <code>max_step_ticks</code> control periods, or an unreachable path.
After an error the instance accepts only fmi2Reset, fmi2SetFMUstate,
fmi2FreeInstance and reads. Passing an FMU state where an instance belongs, or
the reverse, is an error too; the instance lives on. Messages never contain a bare
percent sign, so hosts that format them with printf print them as they are.</p>
"#;

/// The whole page.
pub fn index_html() -> String {
    let mut h = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>QuadLegController</title>\
<style>body{font-family:sans-serif;max-width:70em;margin:2em auto;padding:0 1em}table{border-collapse:collapse}\
td,th{border:1px solid #ccc;padding:2px 6px;text-align:left;vertical-align:top}code{background:#f4f4f4}</style></head><body>\n",
    );
    h.push_str(INTRO);
    h.push_str("<h2>Log categories</h2>\n<ul>\n");
    let info = LegController::info();
    for c in &info.header.log_categories {
        let _ = writeln!(
            h,
            "<li><code>{}</code>: {}</li>",
            c.name,
            esc(c.description)
        );
    }
    h.push_str("</ul>\n");
    for (title, causality) in [
        ("Parameters", Causality::Parameter),
        ("Inputs", Causality::Input),
        ("Outputs", Causality::Output),
    ] {
        let _ = writeln!(
            h,
            "<h2>{title}</h2>\n<table><tr><th>name</th><th>vr</th><th>type</th><th>start</th><th>unit</th><th>range</th><th>description</th></tr>"
        );
        for v in info.variables.iter().filter(|v| v.causality == causality) {
            let (ty, unit, range) = match &v.value {
                Value::Real(a, _) => {
                    let unit = match (a.unit, a.display_unit) {
                        (Some(u), Some(d)) => format!("{u} (shown in {d})"),
                        (Some(u), None) => u.to_owned(),
                        _ => String::new(),
                    };
                    ("Real".to_owned(), unit, a.range.to_string())
                }
                Value::Integer(r, _) => ("Integer".to_owned(), String::new(), r.to_string()),
                Value::Enumeration(t, _) => {
                    let items = info.enum_type(t).map(|e| e.listing()).unwrap_or_default();
                    (format!("Enumeration {t}"), String::new(), items)
                }
                Value::Boolean(_) => ("Boolean".to_owned(), String::new(), String::new()),
                Value::String(_) => ("String".to_owned(), String::new(), String::new()),
            };
            let start = match &v.start {
                Some(Start::Real(x)) => format!("{x:?}"),
                Some(Start::Integer(x)) => x.to_string(),
                Some(Start::Boolean(x)) => x.to_string(),
                Some(Start::String(x)) => esc(x),
                None => String::new(),
            };
            let _ = writeln!(
                h,
                "<tr><td><code>{}</code></td><td>{}</td><td>{ty}</td><td>{start}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                esc(&v.name),
                v.value_reference,
                esc(&unit),
                esc(&range),
                esc(&v.description)
            );
        }
        h.push_str("</table>\n");
    }
    h.push_str("</body></html>\n");
    h
}
