//! docs/visualize.md's table of topics and types is the crate's.

use quadleg_ros2::topics::{self, LegTopics};
use quadleg_ros2::{Topic, schema};

#[test]
fn the_documented_topics_are_the_crates() {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/visualize.md"))
            .expect("docs/visualize.md");
    let table = text
        .split("<!-- topics: checked against quadleg-ros2 by ros2/tests/docs.rs -->\n")
        .nth(1)
        .expect("the topics table's marker");
    let documented: Vec<(String, String)> = table
        .lines()
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .map(|l| {
            let cells: Vec<&str> = l.split('|').map(|c| c.trim().trim_matches('`')).collect();
            (cells[1].to_owned(), cells[2].to_owned())
        })
        .collect();
    let leg = LegTopics::of("<leg>");
    let mut expected: Vec<(String, String)> = Topic::ALL
        .iter()
        .map(|t| (t.name(&leg).to_owned(), t.message_type().name.to_owned()))
        .collect();
    expected.push((
        topics::ROBOT_DESCRIPTION.to_owned(),
        schema::STRING.name.to_owned(),
    ));
    assert_eq!(documented, expected);
}
