//! The results table, one row per run, streamed to CSV and Parquet as rows come.
//!
//! The columns are declared once, in [`columns`]; both writers and `docs/map.md`'s
//! table follow that list.

use std::fs::File;
use std::io::BufWriter;
use std::path::Path as FsPath;
use std::sync::Arc;

use parquet::basic::{ConvertedType, Repetition, Type as Physical};
use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;

use super::boundary::Kept;
use super::row::{Row, Status};
use super::scenario::MapScenario;
use crate::Error;

/// A cell's value.
pub enum Cell<'a> {
    Int(i64),
    Float(f64),
    Text(&'a str),
}

/// A column's type.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Int,
    Float,
    Text,
}

type Get = Box<dyn for<'a> Fn(&'a Row) -> Cell<'a> + Send + Sync>;

/// One column: its name, type, meaning and value.
pub struct Column {
    pub name: String,
    pub kind: Kind,
    pub meaning: String,
    pub get: Get,
}

fn col(name: impl Into<String>, kind: Kind, meaning: impl Into<String>, get: Get) -> Column {
    Column {
        name: name.into(),
        kind,
        meaning: meaning.into(),
        get,
    }
}

/// The table's columns, in order. Parameter axes come after the controller, one
/// column each, named by their FMU parameter.
pub fn columns(scenario: &MapScenario) -> Vec<Column> {
    use Kind::{Float, Int, Text};
    let mut c = vec![
        col(
            "index",
            Int,
            "the grid index (mass uncertainty innermost)",
            Box::new(|r| Cell::Int(r.point.index as i64)),
        ),
        col(
            "controller",
            Text,
            "SMC, TJ or ATJ",
            Box::new(|r| Cell::Text(r.point.controller.name())),
        ),
    ];
    for (i, name) in scenario.params.keys().enumerate() {
        c.push(col(
            name.clone(),
            Float,
            format!("the FMU parameter `{name}`"),
            Box::new(move |r| Cell::Float(r.point.params[i].1)),
        ));
    }
    for (i, axis) in ["x", "y", "z"].into_iter().enumerate() {
        c.push(col(
            format!("direction_{axis}"),
            Float,
            "the deviation's unit direction",
            Box::new(move |r| Cell::Float(r.point.direction[i])),
        ));
    }
    c.push(col(
        "deviation_mm",
        Float,
        "the deviation's magnitude, mm",
        Box::new(|r| Cell::Float(r.point.deviation_mm)),
    ));
    for (i, axis) in ["x", "y", "z"].into_iter().enumerate() {
        c.push(col(
            format!("deviation_{axis}_mm"),
            Float,
            "the deviation's component, mm (magnitude × direction)",
            Box::new(move |r| Cell::Float(r.point.deviation_components_mm()[i])),
        ));
    }
    c.push(col(
        "mass_uncertainty",
        Float,
        "u, as a fraction",
        Box::new(|r| Cell::Float(r.point.mass_uncertainty)),
    ));
    c.push(col(
        "status",
        Text,
        "`ok`, `diverged` or `failed`",
        Box::new(|r| Cell::Text(r.status.as_str())),
    ));
    for (i, axis) in ["x", "y", "z"].into_iter().enumerate() {
        c.push(col(
            format!("rmse_{axis}"),
            Float,
            "RMSE of the tracking error, m",
            Box::new(move |r| Cell::Float(r.outcome.rmse[i])),
        ));
    }
    c.push(col(
        "rmse_norm",
        Float,
        "the norm of the three RMSEs, m",
        Box::new(|r| Cell::Float(r.outcome.rmse_norm)),
    ));
    c.push(col(
        "energy",
        Float,
        "control energy, J",
        Box::new(|r| Cell::Float(r.outcome.energy)),
    ));
    for (i, axis) in ["x", "y", "z"].into_iter().enumerate() {
        c.push(col(
            format!("overshoot_{axis}"),
            Float,
            "overshoot, m",
            Box::new(move |r| Cell::Float(r.outcome.overshoot[i])),
        ));
    }
    for i in 0..3 {
        c.push(col(
            format!("peak_torque_{}", i + 1),
            Float,
            format!("largest absolute torque of joint {}, N·m", i + 1),
            Box::new(move |r| Cell::Float(r.outcome.peak_torque[i])),
        ));
    }
    c.push(col(
        "message",
        Text,
        "empty for `ok`; what went wrong otherwise",
        Box::new(|r| Cell::Text(&r.message)),
    ));
    c
}

/// The columns as a Markdown table, for `docs/map.md` (a test keeps it current).
pub fn markdown(scenario: &MapScenario) -> String {
    let mut s = String::from("| column | type | meaning |\n|---|---|---|\n");
    for c in columns(scenario) {
        let kind = match c.kind {
            Kind::Int => "int64",
            Kind::Float => "float64",
            Kind::Text => "string",
        };
        s.push_str(&format!("| `{}` | {kind} | {} |\n", c.name, c.meaning));
    }
    s
}

fn io(path: &FsPath, e: impl Into<std::io::Error>) -> Error {
    Error::io("write", path)(e.into())
}

fn pq(path: &FsPath, source: parquet::errors::ParquetError) -> Error {
    Error::Parquet {
        path: path.to_path_buf(),
        source,
    }
}

/// Writes rows to `map.csv` and `map.parquet` (one row group per batch).
pub struct TableWriter {
    columns: Vec<Column>,
    csv: csv::Writer<BufWriter<File>>,
    csv_path: std::path::PathBuf,
    parquet: SerializedFileWriter<File>,
    parquet_path: std::path::PathBuf,
}

impl TableWriter {
    pub fn create(dir: &FsPath, scenario: &MapScenario) -> Result<Self, Error> {
        let columns = columns(scenario);
        let csv_path = dir.join("map.csv");
        let file = File::create(&csv_path).map_err(|e| io(&csv_path, e))?;
        let mut csv = csv::Writer::from_writer(BufWriter::new(file));
        csv.write_record(columns.iter().map(|c| c.name.as_str()))
            .map_err(|e| io(&csv_path, e))?;
        let parquet_path = dir.join("map.parquet");
        let file = File::create(&parquet_path).map_err(|e| io(&parquet_path, e))?;
        let parquet = SerializedFileWriter::new(
            file,
            schema(&columns),
            Arc::new(WriterProperties::builder().build()),
        )
        .map_err(|e| pq(&parquet_path, e))?;
        Ok(Self {
            columns,
            csv,
            csv_path,
            parquet,
            parquet_path,
        })
    }

    /// Appends a batch of rows, in index order. Floats go to the CSV as the
    /// shortest digits that read back as the same double (`ryu`), NaN as `NaN`.
    pub fn write(&mut self, rows: &[Row]) -> Result<(), Error> {
        let mut digits = ryu::Buffer::new();
        let mut record = csv::ByteRecord::new();
        for row in rows {
            record.clear();
            for c in &self.columns {
                match (c.get)(row) {
                    Cell::Int(i) => record.push_field(i.to_string().as_bytes()),
                    Cell::Float(x) => record.push_field(digits.format(x).as_bytes()),
                    Cell::Text(s) => record.push_field(s.as_bytes()),
                }
            }
            self.csv
                .write_byte_record(&record)
                .map_err(|e| io(&self.csv_path, e))?;
        }
        self.write_parquet(rows)
            .map_err(|e| pq(&self.parquet_path, e))
    }

    fn write_parquet(&mut self, rows: &[Row]) -> parquet::errors::Result<()> {
        if rows.is_empty() {
            return Ok(());
        }
        let mut group = self.parquet.next_row_group()?;
        for c in &self.columns {
            let mut column = group.next_column()?.expect("one writer per schema column");
            match c.kind {
                Kind::Int => {
                    let v: Vec<i64> = rows
                        .iter()
                        .map(|r| match (c.get)(r) {
                            Cell::Int(i) => i,
                            _ => unreachable!("an Int column"),
                        })
                        .collect();
                    column.typed::<Int64Type>().write_batch(&v, None, None)?;
                }
                Kind::Float => {
                    let v: Vec<f64> = rows
                        .iter()
                        .map(|r| match (c.get)(r) {
                            Cell::Float(x) => x,
                            _ => unreachable!("a Float column"),
                        })
                        .collect();
                    column.typed::<DoubleType>().write_batch(&v, None, None)?;
                }
                Kind::Text => {
                    let v: Vec<ByteArray> = rows
                        .iter()
                        .map(|r| match (c.get)(r) {
                            Cell::Text(s) => ByteArray::from(s),
                            _ => unreachable!("a Text column"),
                        })
                        .collect();
                    column
                        .typed::<ByteArrayType>()
                        .write_batch(&v, None, None)?;
                }
            }
            column.close()?;
        }
        group.close()?;
        Ok(())
    }

    pub fn finish(mut self) -> Result<(), Error> {
        self.csv.flush().map_err(|e| io(&self.csv_path, e))?;
        self.parquet
            .close()
            .map_err(|e| pq(&self.parquet_path, e))?;
        Ok(())
    }
}

/// What the map keeps of each row of a `map.csv` written elsewhere, checking
/// that every row is this scenario's point: the same index, controller,
/// parameters, deviation and mass, to the bit.
pub fn read_kept(scenario: &MapScenario, path: &FsPath) -> Result<Vec<Kept>, Error> {
    let bad = |message: String| Error::Table {
        path: path.to_path_buf(),
        message,
    };
    let mut reader = csv::Reader::from_path(path).map_err(|e| bad(e.to_string()))?;
    let columns = columns(scenario);
    let header = reader.headers().map_err(|e| bad(e.to_string()))?.clone();
    let wanted: Vec<&str> = columns.iter().map(|c| c.name.as_str()).collect();
    if !header.iter().eq(wanted.iter().copied()) {
        let at = header
            .iter()
            .zip(&wanted)
            .position(|(a, b)| a != *b)
            .unwrap_or(header.len().min(wanted.len()));
        let reason = match (header.get(at), wanted.get(at)) {
            (Some(theirs), Some(mine)) => {
                format!("is `{theirs}`, where this scenario's table has `{mine}`")
            }
            (None, Some(mine)) => format!("is missing: this scenario's table has `{mine}` there"),
            (Some(theirs), None) => format!("is `{theirs}`, beyond this scenario's last column"),
            (None, None) => unreachable!("the headers differ"),
        };
        return Err(bad(format!(
            "column {} {reason}; the table is not this scenario's (docs/map.md lists the columns)",
            at + 1
        )));
    }
    let len = scenario.len();
    let mut kept = Vec::with_capacity(len);
    let mut digits = ryu::Buffer::new();
    for (i, record) in reader.records().enumerate() {
        let record = record.map_err(|e| bad(e.to_string()))?;
        if i >= len {
            return Err(bad(format!("more rows than the grid's {len} points")));
        }
        let point = scenario.point(i as u64);
        let key = Row {
            point,
            status: Status::Ok,
            outcome: super::row::Outcome::NAN,
            message: String::new(),
        };
        // The point's own columns, as this side would write them.
        let own = columns.iter().take_while(|c| c.name != "status");
        for (c, field) in own.zip(record.iter()) {
            let mine = match (c.get)(&key) {
                Cell::Int(n) => n.to_string(),
                Cell::Float(x) => digits.format(x).to_owned(),
                Cell::Text(s) => s.to_owned(),
            };
            if mine != field {
                return Err(bad(format!(
                    "row {i}: `{}` is {field}, but this scenario's point has {mine}",
                    c.name
                )));
            }
        }
        let field = |name: &str| {
            let at = columns
                .iter()
                .position(|c| c.name == name)
                .expect("a column");
            record.get(at).unwrap_or_default()
        };
        let number = |name: &str| {
            field(name)
                .parse::<f64>()
                .map_err(|e| bad(format!("row {i}: `{name}`: {e}")))
        };
        let status = match field("status") {
            "ok" => Status::Ok,
            "diverged" => Status::Diverged,
            "failed" => Status::Failed,
            other => return Err(bad(format!("row {i}: `status` is `{other}`"))),
        };
        kept.push(Kept {
            status,
            rmse_norm: number("rmse_norm")?,
            energy: number("energy")?,
        });
    }
    if kept.len() != len {
        return Err(bad(format!(
            "{} rows for the grid's {len} points",
            kept.len()
        )));
    }
    Ok(kept)
}

fn schema(columns: &[Column]) -> Arc<Type> {
    let fields = columns
        .iter()
        .map(|c| {
            let (physical, converted) = match c.kind {
                Kind::Int => (Physical::INT64, ConvertedType::NONE),
                Kind::Float => (Physical::DOUBLE, ConvertedType::NONE),
                Kind::Text => (Physical::BYTE_ARRAY, ConvertedType::UTF8),
            };
            Arc::new(
                Type::primitive_type_builder(&c.name, physical)
                    .with_repetition(Repetition::REQUIRED)
                    .with_converted_type(converted)
                    .build()
                    .expect("a valid column"),
            )
        })
        .collect();
    Arc::new(
        Type::group_type_builder("quadleg_map")
            .with_fields(fields)
            .build()
            .expect("a valid schema"),
    )
}
