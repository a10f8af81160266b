//! `--set key.path=value` overrides applied to a parsed scene table.

use toml::{Table, Value};

/// Sets the scalar at `path` (dot-separated; array elements by index, e.g.
/// `initial.regions.0.state.density`) to `raw`, parsed as a TOML value (number,
/// boolean, string, array), or taken as a string when it does not parse.
/// A missing final key is created, so that optional keys can be set; unknown keys are
/// then refused by the schema with a suggestion.
pub fn apply_override(table: &mut Table, path: &str, raw: &str) -> Result<(), String> {
    // Wrapped once in a Value so that one walker handles tables and arrays alike.
    let mut root = Value::Table(std::mem::take(table));
    let result = set_in(&mut root, path, raw);
    if let Value::Table(t) = root {
        *table = t;
    }
    result
}

fn set_in(root: &mut Value, path: &str, raw: &str) -> Result<(), String> {
    if path.is_empty() || path.split('.').any(str::is_empty) {
        return Err(format!("`{path}` is not a key path (use dots between keys, e.g. time.end)"));
    }
    let value = parse_value(raw);
    let keys: Vec<&str> = path.split('.').collect();
    let (last, parents) = keys.split_last().expect("non-empty path");
    let mut cur = root;
    let mut walked = String::new();
    for key in parents {
        if !walked.is_empty() {
            walked.push('.');
        }
        walked.push_str(key);
        cur = step(cur, key, &walked)?;
    }
    match cur {
        Value::Table(t) => {
            if t.get(*last).is_some_and(Value::is_table) {
                return Err(format!("`{path}` is a table, not a scalar; set one of its keys instead"));
            }
            t.insert((*last).to_string(), value);
            Ok(())
        }
        Value::Array(a) => {
            let idx: usize = last.parse().map_err(|_| format!("`{path}`: `{last}` must be an array index"))?;
            let len = a.len();
            let slot = a.get_mut(idx).ok_or_else(|| format!("`{path}`: index {idx} is out of range (array has {len} elements)"))?;
            *slot = value;
            Ok(())
        }
        _ => Err(format!("`{path}`: its parent is a scalar, not a table")),
    }
}

fn step<'a>(cur: &'a mut Value, key: &str, walked: &str) -> Result<&'a mut Value, String> {
    match cur {
        Value::Table(t) => {
            if !t.contains_key(key) {
                t.insert(key.to_string(), Value::Table(Table::new()));
            }
            Ok(t.get_mut(key).expect("just checked"))
        }
        Value::Array(a) => {
            let idx: usize = key.parse().map_err(|_| format!("`{walked}`: `{key}` must be an array index"))?;
            let len = a.len();
            a.get_mut(idx).ok_or_else(|| format!("`{walked}`: index {idx} is out of range (array has {len} elements)"))
        }
        _ => Err(format!("`{walked}` is a scalar and has no keys")),
    }
}

fn parse_value(raw: &str) -> Value {
    let doc = format!("v = {raw}");
    match doc.parse::<Table>() {
        Ok(mut t) => t.remove("v").unwrap_or_else(|| Value::String(raw.to_string())),
        Err(_) => Value::String(raw.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sets_nested_scalars_and_array_elements() {
        let mut t: Table = "[time]\nend = 1.0\n[[r]]\nd = 1\n[[r]]\nd = 2\n".parse().unwrap();
        apply_override(&mut t, "time.end", "2.5").unwrap();
        apply_override(&mut t, "r.1.d", "7").unwrap();
        apply_override(&mut t, "time.label", "fast").unwrap();
        assert_eq!(t["time"]["end"].as_float(), Some(2.5));
        assert_eq!(t["r"][1]["d"].as_integer(), Some(7));
        assert_eq!(t["time"]["label"].as_str(), Some("fast"));
        assert!(apply_override(&mut t, "r.5.d", "1").unwrap_err().contains("out of range"));
        assert!(apply_override(&mut t, "time", "1").unwrap_err().contains("is a table"));
        assert!(apply_override(&mut t, "time..end", "1").is_err());
    }
}
