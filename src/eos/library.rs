//! Where tabular EOS come from: the tables shipped with mesoshock (embedded in the
//! binary and reachable by name: our analytic `dunite` and `serpentine` made by
//! `mesoshock eos build`, and the vendored M-ANEOS `dunite-aneos` and
//! `serpentine-aneos`) or a file.
//! Loaded tables are cached by name or canonical path, so a scene that validates a
//! table and the set-up that uses it parse it once. The cache shares only the
//! immutable table: every [`load`] gets clamp counters of its own, so that runs in one
//! process (sweep jobs, tests) do not count each other's clamps.

use super::formats::{self, antab, ours};
use super::table::{TableData, TableEos, TableError, TableErrorKind};
use std::collections::HashMap;
use std::path::Path;
use std::sync::{Mutex, OnceLock};

/// The layout of a shipped table's text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShippedFormat {
    /// mesoshock `.mstab`.
    Ours,
    /// iSALE `#ANTAB`.
    Antab,
}

/// A table embedded in the binary.
#[derive(Debug)]
pub struct Shipped {
    /// The name scenes and commands use.
    pub name: &'static str,
    /// The file it was embedded from, relative to the crate root (names it in errors and
    /// in `eos info`).
    pub file: &'static str,
    pub text: &'static str,
    pub format: ShippedFormat,
    /// Where the data come from, appended to the table's description so that `eos info`
    /// shows it and `eos convert` carries it into the new file. Empty for our own
    /// tables, whose files already say how they were made.
    pub provenance: &'static [&'static str],
    /// Licence text that must travel with the data (MIT asks for its notice in every
    /// copy, and the binary is one); `None` when it is mesoshock's own licence.
    pub licence: Option<&'static str>,
}

/// The M-ANEOS licence (`LICENSE` of github.com/isale-code/M-ANEOS, as quoted in
/// data/SOURCES.md).
pub const M_ANEOS_LICENCE: &str = "MIT License

Copyright (c) 2019 M-ANEOS Developers

Permission is hereby granted, free of charge, to any person obtaining a copy
of this software and associated documentation files (the \"Software\"), to deal
in the Software without restriction, including without limitation the rights
to use, copy, modify, merge, publish, distribute, sublicense, and/or sell
copies of the Software, and to permit persons to whom the Software is
furnished to do so, subject to the following conditions:

The above copyright notice and this permission notice shall be included in all
copies or substantial portions of the Software.

THE SOFTWARE IS PROVIDED \"AS IS\", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR
IMPLIED, INCLUDING BUT NOT LIMITED TO THE WARRANTIES OF MERCHANTABILITY,
FITNESS FOR A PARTICULAR PURPOSE AND NONINFRINGEMENT. IN NO EVENT SHALL THE
AUTHORS OR COPYRIGHT HOLDERS BE LIABLE FOR ANY CLAIM, DAMAGES OR OTHER
LIABILITY, WHETHER IN AN ACTION OF CONTRACT, TORT OR OTHERWISE, ARISING FROM,
OUT OF OR IN CONNECTION WITH THE SOFTWARE OR THE USE OR OTHER DEALINGS IN THE
SOFTWARE.
";

/// The shipped tables. The analytic ones are made by `mesoshock eos build`; the
/// `-aneos` ones are the vendored M-ANEOS tables of data/maneos/ (data/SOURCES.md).
pub const SHIPPED: &[Shipped] = &[
    Shipped {
        name: "dunite",
        file: "tables/dunite.mstab",
        text: include_str!("../../tables/dunite.mstab"),
        format: ShippedFormat::Ours,
        provenance: &[],
        licence: None,
    },
    Shipped {
        name: "serpentine",
        file: "tables/serpentine.mstab",
        text: include_str!("../../tables/serpentine.mstab"),
        format: ShippedFormat::Ours,
        provenance: &[],
        licence: None,
    },
    Shipped {
        name: "dunite-aneos",
        file: "data/maneos/dunite_.aneos",
        text: include_str!("../../data/maneos/dunite_.aneos"),
        format: ShippedFormat::Antab,
        provenance: &[
            "shipped table dunite-aneos: data/maneos/dunite_.aneos, embedded byte for byte (sha256 in data/SOURCES.md)",
            "made with M-ANEOS (github.com/isale-code/M-ANEOS @ 58d75bc499a371c98de28d5bd7f772b43f97037f, unmodified)",
            "input deck: data/maneos/input/dunite_.input, 'ANEOS DUNITE WITH MOLECULES' (Benz et al. 1989, mod. G. S. Collins), rho0 3320 kg/m^3",
            "#ANTAB derived from the M-ANEOS SESAME output (data/maneos/dunite_.NEW-SESAME-*.TXT): units and layout only",
            "licence: MIT (M-ANEOS, Copyright (c) 2019 M-ANEOS Developers), not mesoshock's licence; text below and in data/SOURCES.md",
        ],
        licence: Some(M_ANEOS_LICENCE),
    },
    Shipped {
        name: "serpentine-aneos",
        file: "data/maneos/serpentine_.aneos",
        text: include_str!("../../data/maneos/serpentine_.aneos"),
        format: ShippedFormat::Antab,
        provenance: &[
            "shipped table serpentine-aneos: data/maneos/serpentine_.aneos, embedded byte for byte (sha256 in data/SOURCES.md)",
            "made with M-ANEOS (github.com/isale-code/M-ANEOS @ 58d75bc499a371c98de28d5bd7f772b43f97037f, unmodified)",
            "input deck: data/maneos/input/serpent.input, 'ANEOS SERPENTINE' (Brookshaw 1998, USQ Working Paper SC-MC-9813), rho0 2500 kg/m^3",
            "#ANTAB derived from the M-ANEOS SESAME output (data/maneos/serpentine_.NEW-SESAME-*.TXT): units and layout only",
            "licence: MIT (M-ANEOS, Copyright (c) 2019 M-ANEOS Developers), not mesoshock's licence; text below and in data/SOURCES.md",
        ],
        licence: Some(M_ANEOS_LICENCE),
    },
];

/// The shipped table called `name`, if any.
pub fn shipped(name: &str) -> Option<&'static Shipped> {
    SHIPPED.iter().find(|s| s.name == name)
}

impl Shipped {
    /// The parsed table, its description followed by the provenance lines.
    pub fn data(&self) -> Result<TableData, TableError> {
        let mut data = match self.format {
            ShippedFormat::Ours => ours::parse(self.text, self.file)?.data,
            ShippedFormat::Antab => antab::parse(self.text, self.file)?.data,
        };
        data.description.extend(self.provenance.iter().map(|l| l.to_string()));
        Ok(data)
    }
}

/// Names of the shipped tables.
pub fn shipped_names() -> Vec<&'static str> {
    SHIPPED.iter().map(|s| s.name).collect()
}

fn cache() -> &'static Mutex<HashMap<String, TableEos>> {
    static CACHE: OnceLock<Mutex<HashMap<String, TableEos>>> = OnceLock::new();
    CACHE.get_or_init(|| Mutex::new(HashMap::new()))
}

/// Loads `spec`: a shipped table's name, or a path (relative to `base_dir`), with
/// fresh clamp counters (shared by the clones of the result).
pub fn load(spec: &str, base_dir: &Path) -> Result<TableEos, TableError> {
    let key;
    let builder: Box<dyn FnOnce() -> Result<TableEos, TableError>>;
    if let Some(s) = shipped(spec) {
        key = format!("shipped:{}", s.name);
        builder = Box::new(move || TableEos::new(s.data()?, s.file));
    } else {
        let path = base_dir.join(spec);
        if !path.is_file() {
            let names = shipped_names().join(", ");
            return Err(TableError::new(
                spec,
                None,
                TableErrorKind::Io,
                format!("no such table file ({}), and not a shipped table name ({names})", path.display()),
            ));
        }
        key = path.canonicalize().map(|p| p.display().to_string()).unwrap_or_else(|_| path.display().to_string());
        builder = Box::new(move || TableEos::from_file(&path));
    }
    if let Some(t) = cache().lock().expect("table cache").get(&key) {
        return Ok(t.with_fresh_clamps());
    }
    let table = builder()?;
    cache().lock().expect("table cache").insert(key, table.with_fresh_clamps());
    Ok(table)
}

/// Reads any table we can read, by name or path, as data (for `eos info/convert`).
pub fn load_data(spec: &str) -> Result<TableData, TableError> {
    if let Some(s) = shipped(spec) {
        return s.data();
    }
    formats::read_table(Path::new(spec))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two loads of one shipped table share the parsed table but count their clamps
    /// apart (as two runs in one process would); clones of one load count together.
    #[test]
    fn each_load_counts_its_own_clamps() {
        let a = load("dunite", Path::new(".")).unwrap();
        let b = load("dunite", Path::new(".")).unwrap();
        let a2 = a.clone();
        assert!(std::ptr::eq(a.data(), b.data()), "the cache shares the parsed table");
        assert!(a.shares_clamps_with(&a2) && !a.shares_clamps_with(&b));
        let (rho_max, e) = (*a.data().rho.last().unwrap(), a.data().e[0]);
        let _ = a.state(2.0 * rho_max, e);
        let _ = a2.state(2.0 * rho_max, e);
        assert_eq!((a.clamps().rho_high, a2.clamps().rho_high), (2, 2));
        assert_eq!(b.clamps().total(), 0);
        let _ = b.state(2.0 * rho_max, e);
        assert_eq!((a.clamps().rho_high, b.clamps().rho_high), (2, 1));
        b.reset_clamps();
        assert_eq!((a2.clamps().rho_high, b.clamps().total()), (2, 0));
        let c = load("dunite", Path::new(".")).unwrap();
        assert_eq!(c.clamps().total(), 0, "a later load starts from zero");
    }
}
