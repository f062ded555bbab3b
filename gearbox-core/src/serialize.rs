//! `Serialize` helpers for fields whose types serde does not know here (behind the `serde`
//! feature): a complex number as `re`, `im` keys of the enclosing object, a state vector as
//! a list.

use nalgebra::{Complex, SVector};
use serde::ser::{SerializeMap, SerializeSeq, Serializer};

/// A complex number as the two keys `re` and `im` (for `#[serde(flatten, with = …)]`).
pub mod complex_parts {
    use super::*;

    /// Serialize `c` as `{re, im}`.
    pub fn serialize<S: Serializer>(c: &Complex<f64>, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(2))?;
        m.serialize_entry("re", &c.re)?;
        m.serialize_entry("im", &c.im)?;
        m.end()
    }
}

/// A state vector as a list of its values.
pub fn vector<S: Serializer, const N: usize>(x: &SVector<f64, N>, s: S) -> Result<S::Ok, S::Error> {
    let mut q = s.serialize_seq(Some(N))?;
    for v in x.iter() {
        q.serialize_element(v)?;
    }
    q.end()
}
