//! Reading `analyze` / `sweep` results by column name, from CSV (one row per run,
//! a header line) or JSON (one object, or an array of objects, keyed like the CSV
//! columns). Every error names the file, the line (CSV) or record (JSON), the
//! column and the value.

use std::path::Path;

/// A table of results: named columns, rows of text cells with their location.
#[derive(Clone, Debug)]
pub struct ResultsTable {
    file: String,
    columns: Vec<String>,
    rows: Vec<Row>,
}

#[derive(Clone, Debug)]
struct Row {
    /// "line 3" (CSV) or "record 2" (JSON), for messages.
    place: String,
    cells: Vec<Option<String>>,
}

impl ResultsTable {
    /// Reads `path`: JSON when it ends in `.json`, CSV otherwise.
    pub fn load(path: &Path) -> Result<Self, String> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {file}: {e}"))?;
        let is_json = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("json"));
        if is_json { Self::from_json(&text, &file) } else { Self::from_csv(&text, &file) }
    }

    /// Parses CSV text with a header line; `file` names it in messages.
    pub fn from_csv(text: &str, file: &str) -> Result<Self, String> {
        let mut rd = csv::ReaderBuilder::new().trim(csv::Trim::All).comment(Some(b'#')).from_reader(text.as_bytes());
        let columns: Vec<String> = rd.headers().map_err(|e| format!("{file}: header line: {e}"))?.iter().map(str::to_string).collect();
        let mut rows = Vec::new();
        for rec in rd.records() {
            let rec = rec.map_err(|e| format!("{file}: {e}"))?;
            let line = rec.position().map_or(0, |p| p.line());
            let cells = (0..columns.len()).map(|k| rec.get(k).filter(|s| !s.is_empty()).map(str::to_string)).collect();
            rows.push(Row { place: format!("line {line}"), cells });
        }
        if rows.is_empty() {
            return Err(format!("{file}: no data rows after the header"));
        }
        Ok(Self { file: file.into(), columns, rows })
    }

    /// Parses JSON text: an object of column → value, or an array of them.
    pub fn from_json(text: &str, file: &str) -> Result<Self, String> {
        let v: serde_json::Value = serde_json::from_str(text).map_err(|e| format!("{file}: not valid JSON: {e}"))?;
        let records = match v {
            serde_json::Value::Array(a) => a,
            o @ serde_json::Value::Object(_) => vec![o],
            _ => return Err(format!("{file}: expected a JSON object or an array of objects")),
        };
        let mut columns: Vec<String> = Vec::new();
        for r in &records {
            let obj = r.as_object().ok_or_else(|| format!("{file}: expected an array of objects, found {r}"))?;
            for k in obj.keys() {
                if !columns.contains(k) {
                    columns.push(k.clone());
                }
            }
        }
        let rows: Vec<Row> = records
            .iter()
            .enumerate()
            .map(|(n, r)| Row {
                place: format!("record {}", n + 1),
                cells: columns
                    .iter()
                    .map(|c| match r.get(c) {
                        None | Some(serde_json::Value::Null) => None,
                        Some(serde_json::Value::String(s)) => Some(s.clone()),
                        Some(x) => Some(x.to_string()),
                    })
                    .collect(),
            })
            .collect();
        if rows.is_empty() {
            return Err(format!("{file}: no records"));
        }
        Ok(Self { file: file.into(), columns, rows })
    }

    pub fn file(&self) -> &str {
        &self.file
    }
    pub fn len(&self) -> usize {
        self.rows.len()
    }
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }
    pub fn has(&self, column: &str) -> bool {
        self.columns.iter().any(|c| c == column)
    }
    /// Where row `row` is in the file ("line 3", "record 2").
    pub fn place(&self, row: usize) -> &str {
        &self.rows[row].place
    }

    /// Fails unless every one of `names` is a column.
    pub fn require(&self, names: &[&str]) -> Result<(), String> {
        let missing: Vec<&str> = names.iter().copied().filter(|n| !self.has(n)).collect();
        if missing.is_empty() {
            return Ok(());
        }
        Err(format!("{}: missing column(s) {}; the file has: {}", self.file, missing.join(", "), self.columns.join(", ")))
    }

    /// The text in `column` of `row`, if the column exists and the cell is not empty.
    pub fn text(&self, row: usize, column: &str) -> Option<&str> {
        let k = self.columns.iter().position(|c| c == column)?;
        self.rows[row].cells[k].as_deref()
    }

    /// The finite number in `column` of `row`, or an error naming file, place,
    /// column and value.
    pub fn number(&self, row: usize, column: &str) -> Result<f64, String> {
        let at = || format!("{}: {}: column {column}", self.file, self.rows[row].place);
        if !self.has(column) {
            return Err(format!("{}: missing column {column}; the file has: {}", self.file, self.columns.join(", ")));
        }
        let s = self.text(row, column).ok_or_else(|| format!("{}: empty, a number is needed", at()))?;
        match s.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(format!("{}: value `{s}` is not a finite number", at())),
        }
    }

    /// The number in `column` of `row` when the column exists and the cell is not
    /// empty; an error only for a cell that is not a finite number.
    pub fn optional_number(&self, row: usize, column: &str) -> Result<Option<f64>, String> {
        match self.text(row, column) {
            None => Ok(None),
            Some(_) => self.number(row, column).map(Some),
        }
    }
}
