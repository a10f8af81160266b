//! Boundary specifications: `"free_slip"`, `"outflow"`, `"periodic"`, or a table
//! `{ kind = "velocity", velocity = 500.0 }` for a fixed-velocity wall (piston).

use serde::Deserialize;
use serde::de::{self, Deserializer, MapAccess, Visitor};
use std::fmt;

/// The kinds of boundary the solver knows.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum BoundaryKind {
    /// Reflecting wall: zero normal velocity, mirrored thermodynamic state.
    FreeSlip,
    /// Zero-gradient (transmissive) boundary.
    Outflow,
    /// Periodic: the opposite side must be periodic too.
    Periodic,
    /// Wall moving with a fixed normal velocity (m/s, positive along +x or +y);
    /// on an Eulerian grid this is an inflow (or outflow) boundary at that speed.
    Velocity(f64),
}

/// A side's boundary as written in the scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundarySpec(pub BoundaryKind);

impl Default for BoundarySpec {
    fn default() -> Self {
        BoundarySpec(BoundaryKind::FreeSlip)
    }
}

const KINDS: &[&str] = &["free_slip", "outflow", "periodic", "velocity"];

fn kind_from_name<E: de::Error>(name: &str, velocity: Option<f64>) -> Result<BoundaryKind, E> {
    match (name, velocity) {
        ("free_slip", None) => Ok(BoundaryKind::FreeSlip),
        ("outflow", None) => Ok(BoundaryKind::Outflow),
        ("periodic", None) => Ok(BoundaryKind::Periodic),
        ("velocity", Some(v)) => Ok(BoundaryKind::Velocity(v)),
        ("velocity", None) => Err(E::custom("a `velocity` boundary needs a `velocity` key (m/s), e.g. { kind = \"velocity\", velocity = 500.0 }")),
        (k, Some(_)) if KINDS.contains(&k) => Err(E::custom(format!("key `velocity` is only allowed with kind = \"velocity\", not \"{k}\""))),
        (other, _) => Err(E::unknown_variant(other, KINDS)),
    }
}

impl<'de> Deserialize<'de> for BoundarySpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = BoundarySpec;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("one of \"free_slip\", \"outflow\", \"periodic\", or { kind = \"velocity\", velocity = V }")
            }
            fn visit_str<E: de::Error>(self, s: &str) -> Result<BoundarySpec, E> {
                kind_from_name(s, None).map(BoundarySpec)
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<BoundarySpec, A::Error> {
                let mut kind: Option<String> = None;
                let mut velocity: Option<f64> = None;
                while let Some(key) = map.next_key::<String>()? {
                    match key.as_str() {
                        "kind" => kind = Some(map.next_value()?),
                        "velocity" => velocity = Some(map.next_value()?),
                        other => return Err(de::Error::unknown_field(other, &["kind", "velocity"])),
                    }
                }
                let kind = kind.ok_or_else(|| de::Error::missing_field("kind"))?;
                kind_from_name(&kind, velocity).map(BoundarySpec)
            }
        }
        d.deserialize_any(V)
    }
}
