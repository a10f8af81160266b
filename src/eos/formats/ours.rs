//! mesoshock's own table format, `.mstab`: plain text, self-describing, lossless.
//!
//! # Layout
//!
//! ```text
//! #MSTAB 1
//! # Dunite with molecules. M-ANEOS 58d75bc, input/dunite_.input (Benz 1989 mod.)
//! # mesoshock eos build --deck dunite_.input -o dunite.mstab
//! units = SI
//! n_rho = 120
//! n_temp = 60
//! t_ref = 2.98e2
//! rho_ref = 3.32e3
//! p_ref = 1e5
//! entropy = no
//! [rho]
//! 1e-3 1.4016253e-3 ...
//! [temp]
//! 1e0 1e1 ...
//! [p]
//! ...            one line per temperature, n_rho values, density varying fastest
//! [e]
//! ...
//! [cs]
//! ...
//! [end]
//! ```
//!
//! Rules, in order:
//!
//! 1. Line 1 is exactly `#MSTAB 1` (magic and format version; other versions are refused).
//! 2. Then any number of description lines, each starting with `#`; the text is what
//!    follows the `#`, minus one space if there is one (`#` alone is an empty line). The
//!    generator records the exact command that made the table here.
//! 3. Then `key = value` lines (blank lines allowed, no further `#` lines), each key
//!    exactly once, unknown keys refused:
//!    * `units = SI`: the only value; ρ kg/m³, T K, P Pa, E J/kg, c_s m/s, S J/kg/K.
//!    * `n_rho`, `n_temp`: grid sizes (integers ≥ 2).
//!    * `t_ref` (K), `rho_ref` (kg/m³), `p_ref` (Pa): reference state.
//!    * `entropy = yes | no`: whether an `[s]` section follows `[cs]`.
//! 4. Then sections, each a header line `[name]` followed by whitespace-separated
//!    numbers (line breaks free), in this order: `[rho]` (n_rho values, strictly
//!    increasing), `[temp]` (n_temp, strictly increasing), `[p]`, `[e]`, `[cs]`, and
//!    `[s]` if `entropy = yes` (n_rho·n_temp values each, value of node (iT, iRho) at
//!    position `iT·n_rho + iRho`), then the line `[end]`. Only blank lines may follow.
//!    A missing `[end]` means the file is truncated.
//! 5. Numbers are written with Rust's `{:e}` (shortest representation that reads back to
//!    the same f64, e.g. `3.32e3`, `-1.21522454e0`), so write → read is bit-exact; the
//!    reader accepts any decimal real (also Fortran forms).
//!
//! Description lines containing line breaks are split into several lines on writing.

use super::{Located, SourceMap, Token, count, number, tokens_of};
use crate::eos::table::{Quantity, TableData, TableError, TableErrorKind};

/// First line of every `.mstab` file (followed by the version).
pub const MAGIC: &str = "#MSTAB";
/// The format version this code reads and writes.
pub const VERSION: u32 = 1;

/// The `.mstab` text of `data`.
pub fn to_string(data: &TableData) -> String {
    let (nr, nt) = (data.rho.len(), data.temp.len());
    let mut s = String::with_capacity(16 * nr * nt * (3 + data.s.is_some() as usize) + 1000);
    s.push_str(&format!("{MAGIC} {VERSION}\n"));
    for d in &data.description {
        for l in d.split(['\n', '\r']) {
            if l.is_empty() {
                s.push_str("#\n");
            } else {
                s.push_str("# ");
                s.push_str(l);
                s.push('\n');
            }
        }
    }
    s.push_str("units = SI\n");
    s.push_str(&format!("n_rho = {nr}\nn_temp = {nt}\n"));
    s.push_str(&format!("t_ref = {:e}\nrho_ref = {:e}\np_ref = {:e}\n", data.t_ref, data.rho_ref, data.p_ref));
    s.push_str(&format!("entropy = {}\n", if data.s.is_some() { "yes" } else { "no" }));
    let write_1d = |s: &mut String, name: &str, a: &[f64]| {
        s.push_str(&format!("[{name}]\n"));
        for chunk in a.chunks(8) {
            let line: Vec<String> = chunk.iter().map(|x| format!("{x:e}")).collect();
            s.push_str(&line.join(" "));
            s.push('\n');
        }
    };
    let write_2d = |s: &mut String, name: &str, a: &[f64]| {
        s.push_str(&format!("[{name}]\n"));
        for row in a.chunks(nr.max(1)) {
            let line: Vec<String> = row.iter().map(|x| format!("{x:e}")).collect();
            s.push_str(&line.join(" "));
            s.push('\n');
        }
    };
    write_1d(&mut s, "rho", &data.rho);
    write_1d(&mut s, "temp", &data.temp);
    write_2d(&mut s, "p", &data.p);
    write_2d(&mut s, "e", &data.e);
    write_2d(&mut s, "cs", &data.cs);
    if let Some(sv) = &data.s {
        write_2d(&mut s, "s", sv);
    }
    s.push_str("[end]\n");
    s
}

fn err(source: &str, line: usize, kind: TableErrorKind, reason: impl Into<String>) -> TableError {
    TableError::new(source, Some(format!("line {line}")), kind, reason)
}

/// Parses the text of a `.mstab` file named `source`.
pub fn parse(text: &str, source: &str) -> Result<Located, TableError> {
    let lines: Vec<&str> = text.lines().collect();
    let first = lines.first().map(|l| l.trim()).unwrap_or("");
    let version = first.strip_prefix(MAGIC).map(str::trim);
    match version {
        Some(v) if v == VERSION.to_string() => {}
        Some(v) => {
            return Err(err(source, 1, TableErrorKind::Format, format!("unsupported {MAGIC} version {v:?} (this code reads {VERSION})")));
        }
        None => return Err(err(source, 1, TableErrorKind::Format, format!("first line is not `{MAGIC} {VERSION}`"))),
    }
    let mut i = 1;
    let mut description = Vec::new();
    while i < lines.len() && lines[i].starts_with('#') {
        let rest = &lines[i][1..];
        description.push(rest.strip_prefix(' ').unwrap_or(rest).to_string());
        i += 1;
    }
    // keys
    const KEYS: [&str; 7] = ["units", "n_rho", "n_temp", "t_ref", "rho_ref", "p_ref", "entropy"];
    let mut vals: [Option<(String, usize)>; 7] = Default::default();
    while i < lines.len() && !lines[i].trim_start().starts_with('[') {
        let l = lines[i].trim();
        let ln = i + 1;
        i += 1;
        if l.is_empty() {
            continue;
        }
        if l.starts_with('#') {
            return Err(err(source, ln, TableErrorKind::Format, "description (`#`) lines belong before the keys"));
        }
        let Some((k, v)) = l.split_once('=') else {
            return Err(err(source, ln, TableErrorKind::Format, format!("expected `key = value`, found {l:?}")));
        };
        let (k, v) = (k.trim(), v.trim());
        let Some(slot) = KEYS.iter().position(|&x| x == k) else {
            return Err(err(source, ln, TableErrorKind::Format, format!("unknown key `{k}`, expected one of {}", KEYS.join(", "))));
        };
        if vals[slot].is_some() {
            return Err(err(source, ln, TableErrorKind::Format, format!("key `{k}` given twice")));
        }
        vals[slot] = Some((v.to_string(), ln));
    }
    let get = |slot: usize| -> Result<(String, usize), TableError> {
        vals[slot].clone().ok_or_else(|| err(source, i.min(lines.len()).max(1), TableErrorKind::Format, format!("missing key `{}`", KEYS[slot])))
    };
    let (units, uln) = get(0)?;
    if units != "SI" {
        return Err(err(source, uln, TableErrorKind::Format, format!("units = {units:?}: only `SI` is defined")));
    }
    let size = |slot: usize| -> Result<usize, TableError> {
        let (v, ln) = get(slot)?;
        let tok = Token { text: &v, line: ln as u32, col: 1 };
        let n = count(&tok, source, KEYS[slot])?;
        if !(2..=100_000_000).contains(&n) {
            return Err(err(source, ln, TableErrorKind::Count, format!("{} = {n} must lie in 2..=100000000", KEYS[slot])));
        }
        Ok(n)
    };
    let nr = size(1)?;
    let nt = size(2)?;
    if nr.checked_mul(nt).is_none_or(|n| n > 500_000_000) {
        return Err(err(source, 1, TableErrorKind::Count, format!("implausible sizes n_rho = {nr}, n_temp = {nt}")));
    }
    let real = |slot: usize| -> Result<f64, TableError> {
        let (v, ln) = get(slot)?;
        let tok = Token { text: &v, line: ln as u32, col: 1 };
        number(&tok, source)
    };
    let (t_ref, rho_ref, p_ref) = (real(3)?, real(4)?, real(5)?);
    let (ent, eln) = get(6)?;
    let has_s = match ent.as_str() {
        "yes" => true,
        "no" => false,
        _ => return Err(err(source, eln, TableErrorKind::Format, format!("entropy = {ent:?}: expected yes or no"))),
    };
    // sections
    let n = nr * nt;
    let mut expected: Vec<(&str, Quantity, usize)> =
        vec![("rho", Quantity::Rho, nr), ("temp", Quantity::Temp, nt), ("p", Quantity::Pressure, n), ("e", Quantity::Energy, n), ("cs", Quantity::Sound, n)];
    if has_s {
        expected.push(("s", Quantity::Entropy, n));
    }
    let mut arrays: Vec<Vec<f64>> = Vec::new();
    let mut positions: Vec<(u32, u32)> = Vec::new();
    let mut map = SourceMap::default();
    let mut spans = Vec::new();
    for (name, q, len) in &expected {
        let want = format!("[{name}]");
        match lines.get(i) {
            Some(l) if l.trim() == want => {}
            Some(l) => {
                return Err(err(source, i + 1, TableErrorKind::Format, format!("expected section `{want}`, found {:?}", l.trim())));
            }
            None => {
                return Err(err(source, lines.len(), TableErrorKind::Truncated, format!("truncated: the file ends before section `{want}`")));
            }
        }
        let header_line = i + 1;
        i += 1;
        let start = positions.len();
        // The claimed size is checked against the values actually found below; each
        // value takes at least two bytes of text, which bounds the reservation.
        let mut a = Vec::with_capacity((*len).min(text.len() / 2));
        while i < lines.len() && !lines[i].trim_start().starts_with('[') {
            for t in tokens_of(lines[i], i as u32 + 1) {
                a.push(number(&t, source)?);
                positions.push((t.line, t.col));
                if a.len() == len + 1 {
                    return Err(TableError::new(
                        source,
                        Some(format!("line {}, column {}", t.line, t.col)),
                        TableErrorKind::Count,
                        format!("wrong counts: section `{want}` (line {header_line}) should hold {len} values; {:?} is one too many", t.text),
                    ));
                }
            }
            i += 1;
        }
        if a.len() < *len {
            let (kind, what) = if i >= lines.len() { (TableErrorKind::Truncated, "truncated") } else { (TableErrorKind::Count, "wrong counts") };
            return Err(err(
                source,
                i.min(lines.len()).max(1),
                kind,
                format!("{what}: section `{want}` (line {header_line}) holds {} values, expected {len}", a.len()),
            ));
        }
        spans.push((*q, start, *len));
        arrays.push(a);
    }
    match lines.get(i) {
        Some(l) if l.trim() == "[end]" => {}
        Some(l) => {
            return Err(err(source, i + 1, TableErrorKind::Format, format!("expected `[end]`, found {:?}", l.trim())));
        }
        None => {
            return Err(err(source, lines.len(), TableErrorKind::Truncated, "truncated: the file ends without `[end]`"));
        }
    }
    if let Some(k) = (i + 1..lines.len()).find(|&k| !lines[k].trim().is_empty()) {
        return Err(err(source, k + 1, TableErrorKind::Format, "text after `[end]`"));
    }
    let f = map.add_file(source, positions);
    for (q, start, len) in spans {
        map.add_span(q, f, start, 1, len);
    }
    let mut it = arrays.into_iter();
    let (rho, temp, p, e, cs) = (it.next().unwrap(), it.next().unwrap(), it.next().unwrap(), it.next().unwrap(), it.next().unwrap());
    let s = it.next();
    Ok(Located { data: TableData { description, rho, temp, p, e, cs, s, t_ref, rho_ref, p_ref }, map })
}
