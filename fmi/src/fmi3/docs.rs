//! `documentation/index.html` of an FMI 3.0 FMU, from the same description as its
//! `modelDescription.xml`: what the FMU is, its variables as FMI 3.0 numbers them,
//! what it supports and why not the rest, and how to import it into Simulink.

use std::fmt::Write as _;

use super::api::why;
use crate::Model;
use crate::html::escape as esc;
use crate::info::ModelInfo;
use crate::variable::{Causality, Start, Value};

fn start_text(start: &Option<Start>) -> String {
    match start {
        Some(Start::Real(x)) => format!("{x:?}"),
        Some(Start::Integer(x)) => x.to_string(),
        Some(Start::Boolean(x)) => x.to_string(),
        Some(Start::String(x)) => esc(x),
        None => String::new(),
    }
}

const GENERIC: &str = r#"<h2>FMI 3.0</h2>
<p>This is the FMI 3.0 co-simulation version of the FMU; the same model also ships
as an FMI 2.0 FMU. The two share the model code and its checks, and compute the
same numbers.</p>
<ul>
<li><b>Arrays.</b> A vector is one variable with a dimension: <code>q</code> is one
Float64 of 3 elements where FMI 2.0 has <code>q[1]</code>, <code>q[2]</code>,
<code>q[3]</code>. Get and set it with one value reference and 3 values; start
values are listed element by element. Messages name single elements as
<code>q[1]</code>.</li>
<li><b>Value references</b> count the variables below from 1 in table order;
0 is <code>time</code>, the independent variable, which may be read but not set.
The <code>nValues</code> of every get and set must be the number of values the
value references hold (an array counts each element).</li>
<li><b>Types.</b> Reals are Float64, integers Int32, Booleans Boolean, strings
String. An enumeration is read and written with fmi3GetInt64 and fmi3SetInt64.</li>
</ul>

<h2>Importing into Simulink</h2>
<p>Simulink imports FMI 3.0 co-simulation FMUs from R2023b on.</p>
<ol>
<li>Add an <b>FMU Import</b> block (Simulink Extras / FMU Import, or type "FMU" in
the library browser) and select the .fmu. It imports as a co-simulation FMU.</li>
<li>Set parameters on the block's <b>Parameters</b> tab. An array parameter takes a
MATLAB vector of its length, such as <code>[0.02 0.004 -0.012]</code>; an
enumeration takes one of its item names.</li>
<li>Array inputs and outputs are one vector port each, of their length: connect a
3-element signal, or use a Demux to reach single elements.</li>
<li>Give the block a fixed sample time (or the model a fixed step) that the FMU
accepts; the default experiment's step size always works.</li>
<li>Operating points and Fast Restart work: the FMU gets, sets and serializes its
state.</li>
</ol>

<h2>What the FMU supports</h2>
<p>Co-Simulation without Event Mode, intermediate updates or early return: after
fmi3ExitInitializationMode the FMU is in Step Mode, and fmi3DoStep always returns
with <code>eventHandlingNeeded</code>, <code>terminateSimulation</code> and
<code>earlyReturn</code> false and <code>lastSuccessfulTime</code> the time reached.
fmi3InstantiateCoSimulation refuses <code>eventModeUsed = true</code> and a
non-empty <code>requiredIntermediateVariables</code>. Every FMI 3.0 function is
exported; those the FMU does not support return fmi3Error with the reason in the
log:</p>
<ul>
"#;

const ERRORS: &str = r#"<h2>Errors</h2>
<p>Every call is checked against the FMI 3.0 co-simulation state machine; an
illegal call sequence, an unknown value reference or one of another type, a wrong
<code>nValues</code>, a NULL array, a NaN or out-of-range value, or a value that is
no item of its enumeration is refused with fmi3Error and a message that names it.
Nothing is set unless every value of the call is valid. After an error the instance
is in FMI 3.0's Terminated state, which the messages call Error: values may be
read, a saved FMU state restored, and fmi3Reset starts over. After fmi3Fatal only
fmi3FreeInstance is allowed. An FMU state passed where the instance belongs, or the
reverse, is an error too, and the instance lives on. Errors are always logged;
other messages only for the categories the host enabled.</p>
"#;

/// The whole page.
pub fn index_html<M: Model>(info: &ModelInfo<M>) -> String {
    let h = &info.header;
    let mut page = format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{name}</title>\
<style>body{{font-family:sans-serif;max-width:70em;margin:2em auto;padding:0 1em}}table{{border-collapse:collapse}}\
td,th{{border:1px solid #ccc;padding:2px 6px;text-align:left;vertical-align:top}}code{{background:#f4f4f4}}</style></head><body>\n\
<h1>{name}</h1>\n<p>{description}.</p>\n",
        name = esc(h.model_name),
        description = esc(h.description),
    );
    page.push_str(GENERIC);
    for (functions, reason) in [
        (
            "fmi3InstantiateModelExchange and the Model Exchange functions",
            why::MODEL_EXCHANGE,
        ),
        (
            "fmi3InstantiateScheduledExecution, fmi3ActivateModelPartition",
            why::SCHEDULED_EXECUTION,
        ),
        (
            "fmi3EnterEventMode, fmi3EnterStepMode, fmi3EvaluateDiscreteStates, fmi3UpdateDiscreteStates",
            why::EVENT_MODE,
        ),
        (
            "fmi3GetNumberOfVariableDependencies, fmi3GetVariableDependencies",
            why::DEPENDENCIES,
        ),
        ("fmi3GetDirectionalDerivative", why::DIRECTIONAL),
        ("fmi3GetAdjointDerivative", why::ADJOINT),
        (
            "fmi3EnterConfigurationMode, fmi3ExitConfigurationMode",
            why::CONFIGURATION,
        ),
        ("the interval and shift functions", why::CLOCKS),
        ("fmi3GetOutputDerivatives", why::OUTPUT_DERIVATIVES),
    ] {
        let _ = writeln!(page, "<li>{}: {}.</li>", esc(functions), esc(reason));
    }
    page.push_str(
        "</ul>\n<p>The typed getters and setters of types no variable has (Float32, Int8, \
UInt8, Int16, UInt16, UInt32, UInt64, Binary, Clock) answer fmi3OK for no value \
references and fmi3Error, naming the value reference, for any.</p>\n",
    );
    page.push_str(ERRORS);
    page.push_str("<h2>Log categories</h2>\n<ul>\n");
    for c in &h.log_categories {
        let _ = writeln!(
            page,
            "<li><code>{}</code>: {}</li>",
            c.name,
            esc(c.description)
        );
    }
    page.push_str("</ul>\n");
    for (title, causality) in [
        ("Parameters", Causality::Parameter),
        ("Inputs", Causality::Input),
        ("Outputs", Causality::Output),
    ] {
        let _ = writeln!(
            page,
            "<h2>{title}</h2>\n<table><tr><th>name</th><th>vr</th><th>type</th><th>elements</th><th>start</th><th>unit</th><th>range</th><th>description</th></tr>"
        );
        for (index, g) in info.groups().iter().enumerate() {
            let vars = g.variables(info);
            let first = &vars[0];
            if first.causality != causality {
                continue;
            }
            let (ty, unit, range) = match &first.value {
                Value::Real(a, _) => {
                    let unit = match (a.unit, a.display_unit) {
                        (Some(u), Some(d)) => format!("{u} (shown in {d})"),
                        (Some(u), None) => u.to_owned(),
                        _ => String::new(),
                    };
                    ("Float64".to_owned(), unit, a.range.to_string())
                }
                Value::Integer(r, _) => ("Int32".to_owned(), String::new(), r.to_string()),
                Value::Enumeration(t, _) => {
                    let items = info.enum_type(t).map(|e| e.listing()).unwrap_or_default();
                    (format!("Enumeration {t} (Int64)"), String::new(), items)
                }
                Value::Boolean(_) => ("Boolean".to_owned(), String::new(), String::new()),
                Value::String(_) => ("String".to_owned(), String::new(), String::new()),
            };
            let starts: Vec<String> = vars.iter().map(|v| start_text(&v.start)).collect();
            let _ = writeln!(
                page,
                "<tr><td><code>{}</code></td><td>{}</td><td>{ty}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                esc(g.name(info)),
                super::value_reference(index),
                if g.is_array(info) {
                    g.len.to_string()
                } else {
                    "scalar".to_owned()
                },
                starts.join(" "),
                esc(&unit),
                esc(&range),
                esc(g.description(info))
            );
        }
        page.push_str("</table>\n");
    }
    page.push_str("</body></html>\n");
    page
}
