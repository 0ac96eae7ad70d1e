//! The tables of the guidance laws (`[mission.guidance]`, `[mission.upper]`)
//! as the file gives them: the law's name (`program`, `mode`) and the keys
//! the registered laws declare, each value typed by its declared
//! [`KeyKind`]; and [`Reader`], the laws' view of such a table
//! ([`Keys`]), which notes where each value was written.
//!
//! serde is driven as its derive would drive it for a struct with one field
//! per key, so a key no law declares, a value of the wrong type or a
//! missing name give the same messages, at the same places.

use super::ctx::Ctx;
use crate::guidance::law::{Key, KeyError, KeyKind, Keys};
use crate::guidance::{Guidance, Upper};
use serde::de::{self, DeserializeSeed, Deserializer, MapAccess, SeqAccess, Visitor};
use serde::Deserialize;
use std::fmt;
use std::marker::PhantomData;
use std::ops::Range;
use std::sync::OnceLock;
use toml::Spanned;

/// A registry of laws a table picks from by name.
pub(super) trait Registry: 'static {
    /// The raw type's name in serde's messages (`RawGuidance`).
    const STRUCT: &'static str;
    /// The key that names the law (`program`).
    const SELECTOR: &'static str;
    /// The registered laws' keys, each once, in the registry's order.
    fn keys() -> &'static [Key];
    /// [`Registry::SELECTOR`], then the names of [`Registry::keys`].
    fn fields() -> &'static [&'static str];
}

/// The ascent programs of `[mission.guidance]`.
pub(super) struct Ascent;
/// The vacuum-phase modes of `[mission.upper]`.
pub(super) struct Vacuum;

/// `[mission.guidance]` as the file gives it.
pub(super) type RawGuidance = RawLaw<Ascent>;
/// `[mission.upper]` as the file gives it.
pub(super) type RawUpper = RawLaw<Vacuum>;

/// Each key once, in the order of the laws' declarations.
fn union(laws: impl Iterator<Item = &'static [Key]>) -> Vec<Key> {
    let mut out: Vec<Key> = Vec::new();
    for key in laws.flatten() {
        if !out.iter().any(|k| k.name == key.name) {
            out.push(*key);
        }
    }
    out
}

fn fields_of(selector: &'static str, keys: &[Key]) -> Vec<&'static str> {
    std::iter::once(selector).chain(keys.iter().map(|k| k.name)).collect()
}

impl Registry for Ascent {
    const STRUCT: &'static str = "RawGuidance";
    const SELECTOR: &'static str = "program";
    fn keys() -> &'static [Key] {
        static KEYS: OnceLock<Vec<Key>> = OnceLock::new();
        KEYS.get_or_init(|| union(Guidance::registered().iter().map(|g| g.law().keys())))
    }
    fn fields() -> &'static [&'static str] {
        static FIELDS: OnceLock<Vec<&'static str>> = OnceLock::new();
        FIELDS.get_or_init(|| fields_of(Self::SELECTOR, Self::keys()))
    }
}

impl Registry for Vacuum {
    const STRUCT: &'static str = "RawUpper";
    const SELECTOR: &'static str = "mode";
    fn keys() -> &'static [Key] {
        static KEYS: OnceLock<Vec<Key>> = OnceLock::new();
        KEYS.get_or_init(|| union(Upper::registered().iter().map(|u| u.law().keys())))
    }
    fn fields() -> &'static [&'static str] {
        static FIELDS: OnceLock<Vec<&'static str>> = OnceLock::new();
        FIELDS.get_or_init(|| fields_of(Self::SELECTOR, Self::keys()))
    }
}

/// The file keys of the law table a raw type names (for the schema's test
/// of raw.rs), relative to the table.
#[cfg(test)]
pub(super) fn fields_of_type(name: &str) -> Option<&'static [&'static str]> {
    match name {
        "RawGuidance" => Some(Ascent::fields()),
        "RawUpper" => Some(Vacuum::fields()),
        _ => None,
    }
}

/// A value of a law's key, typed by its [`KeyKind`].
pub(super) enum RawValue {
    Number(Spanned<f64>),
    Word(Spanned<String>),
    Flag(Spanned<bool>),
    Pairs(Spanned<Vec<Vec<f64>>>),
}

impl RawValue {
    pub(super) fn span(&self) -> Range<usize> {
        match self {
            RawValue::Number(v) => v.span(),
            RawValue::Word(v) => v.span(),
            RawValue::Flag(v) => v.span(),
            RawValue::Pairs(v) => v.span(),
        }
    }
}

/// A law's table: its name and the keys given, in the file's order.
pub(super) struct RawLaw<R> {
    /// The law's name (`program = "gravity-turn"`).
    pub(super) name: Spanned<String>,
    /// The keys given besides the name.
    pub(super) given: Vec<(Key, RawValue)>,
    registry: PhantomData<R>,
}

impl<R> RawLaw<R> {
    /// The value given at `key`.
    pub(super) fn get(&self, key: &str) -> Option<&RawValue> {
        self.given.iter().find(|(k, _)| k.name == key).map(|(_, v)| v)
    }
}

/// A key's index in [`Registry::fields`], or serde's unknown-field error.
struct FieldSeed(&'static [&'static str]);

impl<'de> DeserializeSeed<'de> for FieldSeed {
    type Value = usize;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<usize, D::Error> {
        d.deserialize_identifier(self)
    }
}

impl<'de> Visitor<'de> for FieldSeed {
    type Value = usize;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("field identifier")
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<usize, E> {
        self.0.iter().position(|f| *f == v).ok_or_else(|| E::unknown_field(v, self.0))
    }
}

/// A value of the kind its key declares.
struct ValueSeed(KeyKind);

impl<'de> DeserializeSeed<'de> for ValueSeed {
    type Value = RawValue;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<RawValue, D::Error> {
        Ok(match self.0 {
            KeyKind::Number => RawValue::Number(Spanned::deserialize(d)?),
            KeyKind::Word(_) => RawValue::Word(Spanned::deserialize(d)?),
            KeyKind::Flag => RawValue::Flag(Spanned::deserialize(d)?),
            KeyKind::Pairs(..) => RawValue::Pairs(Spanned::deserialize(d)?),
        })
    }
}

struct LawVisitor<R>(PhantomData<R>);

impl<'de, R: Registry> Visitor<'de> for LawVisitor<R> {
    type Value = RawLaw<R>;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "struct {}", R::STRUCT)
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<RawLaw<R>, A::Error> {
        let (mut name, mut given) = (None, Vec::new());
        while let Some(i) = map.next_key_seed(FieldSeed(R::fields()))? {
            if i == 0 {
                if name.is_some() {
                    return Err(de::Error::duplicate_field(R::SELECTOR));
                }
                name = Some(map.next_value::<Spanned<String>>()?);
                continue;
            }
            let key = R::keys()[i - 1];
            if given.iter().any(|(k, _): &(Key, RawValue)| k.name == key.name) {
                return Err(de::Error::duplicate_field(key.name));
            }
            given.push((key, map.next_value_seed(ValueSeed(key.kind))?));
        }
        let name = name.ok_or_else(|| de::Error::missing_field(R::SELECTOR))?;
        Ok(RawLaw { name, given, registry: PhantomData })
    }

    /// A table written as an array, as serde's derive reads a struct: every
    /// field, in order.
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<RawLaw<R>, A::Error> {
        let n = R::fields().len();
        let short = |i: usize| {
            let expected = format!("struct {} with {n} element{}", R::STRUCT, if n == 1 { "" } else { "s" });
            de::Error::invalid_length(i, &expected.as_str())
        };
        let name = seq.next_element::<Spanned<String>>()?.ok_or_else(|| short(0))?;
        let mut given = Vec::new();
        for (i, key) in R::keys().iter().enumerate() {
            let v = seq.next_element_seed(ValueSeed(key.kind))?.ok_or_else(|| short(i + 1))?;
            given.push((*key, v));
        }
        Ok(RawLaw { name, given, registry: PhantomData })
    }
}

impl<'de, R: Registry> Deserialize<'de> for RawLaw<R> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_struct(R::STRUCT, R::fields(), LawVisitor::<R>(PhantomData))
    }
}

/// A law's view of its table ([`Keys`]): each value it reads is noted at
/// `place.key` (`mission.guidance.tau_s`) for the messages of the rules.
pub(super) struct Reader<'a, 'c, R> {
    pub(super) ctx: &'a mut Ctx<'c>,
    pub(super) raw: &'a RawLaw<R>,
    pub(super) place: &'static str,
}

impl<R> Keys for Reader<'_, '_, R> {
    fn number(&mut self, key: &'static str) -> Option<f64> {
        let Some(RawValue::Number(v)) = self.raw.get(key) else { return None };
        self.ctx.note(format!("{}.{key}", self.place), key, v);
        Some(*v.get_ref())
    }

    fn word(&mut self, key: &'static str) -> Option<String> {
        let Some(RawValue::Word(v)) = self.raw.get(key) else { return None };
        Some(v.get_ref().clone())
    }

    fn flag(&mut self, key: &'static str) -> Option<bool> {
        let Some(RawValue::Flag(v)) = self.raw.get(key) else { return None };
        Some(*v.get_ref())
    }

    fn pairs(&mut self, key: &'static str) -> Result<Option<Vec<(f64, f64)>>, KeyError> {
        let Some(RawValue::Pairs(v)) = self.raw.get(key) else { return Ok(None) };
        self.ctx.note_table(format!("{}.{key}", self.place), key, v.span());
        let rows = v.get_ref().iter().enumerate();
        let pair = |(index, row): (usize, &Vec<f64>)| match row[..] {
            [a, b] => Ok((a, b)),
            _ => Err(KeyError::NotAPair { key, index }),
        };
        rows.map(pair).collect::<Result<Vec<_>, _>>().map(Some)
    }
}

/// `"a"`, `"a" or "b"`, `"a", "b" or "c"`.
pub(super) fn one_of(words: &[&str]) -> String {
    let quoted: Vec<String> = words.iter().map(|w| format!("\"{w}\"")).collect();
    and_or(&quoted, "or")
}

/// `a`, `a and b`, `a, b and c` (with `or` instead of `and` as asked).
pub(super) fn and_or(items: &[String], word: &str) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [head @ .., last] => format!("{} {word} {last}", head.join(", ")),
    }
}

#[cfg(test)]
mod tests;
