//! Serde adapter that stores a [`RuleBase`] as its JSON text.
//!
//! For embedding a rule base in a non-self-describing format (such as an FMU state encoded
//! with postcard): the rule base's own serde form skips absent optional fields, which only a
//! self-describing format can read back. Use as `#[serde(with = "fuzzy::as_json")]`.

use crate::RuleBase;
use serde::{Deserialize, Deserializer, Serializer};

/// Writes the rule base as one JSON string (numbers round-trip exactly).
pub fn serialize<S: Serializer>(rule_base: &RuleBase, s: S) -> Result<S::Ok, S::Error> {
    let text = serde_json::to_string(rule_base).map_err(serde::ser::Error::custom)?;
    s.serialize_str(&text)
}

/// Reads a rule base written by [`serialize`].
pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<RuleBase, D::Error> {
    let text = String::deserialize(d)?;
    RuleBase::from_json_str(&text).map_err(serde::de::Error::custom)
}
