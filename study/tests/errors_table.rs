//! docs/study.md's table of bad input is the program's: every row is run, and
//! its message must be the one the program gives, word for word.

use quadleg_study::map::MapScenario;
use quadleg_study::study::Scenario;

const DOC: &str = include_str!("../../docs/study.md");

/// The map scenario each map row is added to: the doc's one `toml` block in
/// its "Bad input" section.
fn base_map(section: &str) -> toml::Table {
    let start = section.find("```toml\n").expect("the base map scenario") + 8;
    let end = start + section[start..].find("```").expect("its end");
    section[start..end].parse().expect("the base map parses")
}

/// A row's file: its code spans, one line each, laid over `base`.
fn file(base: &toml::Table, spans: &[&str]) -> String {
    let row: toml::Table = spans.join("\n").parse().expect("a row is TOML");
    let mut merged = base.clone();
    for (key, value) in row {
        match (merged.get_mut(&key), value) {
            (Some(toml::Value::Table(mine)), toml::Value::Table(theirs)) => mine.extend(theirs),
            (_, value) => {
                merged.insert(key, value);
            }
        }
    }
    toml::to_string(&merged).unwrap()
}

fn spans(cell: &str) -> Vec<&str> {
    cell.split('`').skip(1).step_by(2).collect()
}

#[test]
fn every_row_of_the_bad_input_table_is_the_programs_message() {
    let section = &DOC[DOC.find("## Bad input").expect("the section")..];
    let base = base_map(section);
    let mut rows = 0;
    let mut wrong = Vec::new();
    for line in section
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| bad input"))
    {
        let cells: Vec<&str> = line.trim_matches('|').split(" | ").map(str::trim).collect();
        let [what, kind, says, message] = cells[..] else {
            panic!("a row has four cells: {line}");
        };
        let text = match kind {
            "map" => file(&base, &spans(says)),
            "study" => file(&toml::Table::new(), &spans(says)),
            other => panic!("`{other}` is not a scenario kind"),
        };
        let got = match kind {
            "map" => MapScenario::from_toml(&text, "FILE").map(|_| ()),
            _ => Scenario::from_toml(&text, "FILE").map(|_| ()),
        }
        .map_err(|e| e.to_string());
        let got = match got {
            Ok(()) => "accepted".to_owned(),
            Err(e) => e.strip_prefix("FILE: ").unwrap_or(&e).replace('|', "\\|"),
        };
        // The doc's cell: code spans unquoted, `\|` as written.
        let documented = message.trim_matches('"');
        if got != documented {
            wrong.push(format!(
                "{what} ({kind}):\n  doc:     {documented}\n  program: {got}"
            ));
        }
        for word in ["usize", "u32", "f64", "i64"] {
            assert!(!got.contains(word), "{what}: a Rust type name in `{got}`");
        }
        rows += 1;
    }
    assert!(rows >= 12, "{rows} rows");
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
