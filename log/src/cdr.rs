//! The binary channel encoding: ROS 2 CDR messages (`cdr`, little-endian XCDR1, as ROS 2
//! and Foxglove write them) with a ROS 2 message definition as schema (`ros2msg`).
//!
//! Both are derived from the channel's JSON form through serde, so the JSON, the CDR bytes
//! and the message definition cannot disagree: [`to_cdr`] writes a value's fields in the
//! order serde visits them, and [`ros2msg`] names the same fields, in the same order, with
//! the ROS 2 type of each (`uint64`, `float32`, `string`, a nested message for a nested
//! struct), and each field's description from the JSON Schema as a comment. A field added to
//! a JSON form therefore reaches both at once.
//!
//! Supported: booleans, integers, floats, strings and structs (what the JSON forms use);
//! anything else (options, sequences, maps, enums) is refused with
//! [`CdrError::Unsupported`].

use serde::ser::{self, Impossible, Serialize, SerializeStruct};
use serde_json::Value;

/// The 4-byte CDR encapsulation header: plain CDR, little-endian.
pub const CDR_LE: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// Why a value could not be written as CDR or described as a message definition.
#[derive(Debug, thiserror::Error)]
pub enum CdrError {
    /// A serde shape this encoding does not carry (see the module docs).
    #[error("CDR: {0} is not supported")]
    Unsupported(&'static str),
    /// A custom serialisation error.
    #[error("CDR: {0}")]
    Custom(String),
}

impl ser::Error for CdrError {
    fn custom<T: std::fmt::Display>(msg: T) -> Self {
        CdrError::Custom(msg.to_string())
    }
}

/// Replaces `out` with the CDR message of `v`: the encapsulation header, then every field
/// in order, each aligned to its own size (relative to the end of the header).
pub fn to_cdr<T: Serialize + ?Sized>(v: &T, out: &mut Vec<u8>) -> Result<(), CdrError> {
    out.clear();
    out.extend_from_slice(&CDR_LE);
    v.serialize(&mut CdrWriter { out })
}

struct CdrWriter<'a> {
    out: &'a mut Vec<u8>,
}

impl CdrWriter<'_> {
    fn put<const N: usize>(&mut self, bytes: [u8; N]) {
        let pad = (N - (self.out.len() - CDR_LE.len()) % N) % N;
        self.out.extend_from_slice(&[0u8; 8][..pad]);
        self.out.extend_from_slice(&bytes);
    }
}

macro_rules! unsupported {
    ($($f:ident($($t:ty),*) $what:literal;)*) => {
        $(fn $f(self, $(_: $t),*) -> Result<Self::Ok, Self::Error> {
            Err(CdrError::Unsupported($what))
        })*
    };
}

/// The serde shapes both serialisers refuse, with their associated types.
macro_rules! refused_shapes {
    () => {
        type SerializeSeq = Impossible<Self::Ok, CdrError>;
        type SerializeTuple = Impossible<Self::Ok, CdrError>;
        type SerializeTupleStruct = Impossible<Self::Ok, CdrError>;
        type SerializeTupleVariant = Impossible<Self::Ok, CdrError>;
        type SerializeMap = Impossible<Self::Ok, CdrError>;
        type SerializeStructVariant = Impossible<Self::Ok, CdrError>;
        unsupported! {
            serialize_char(char) "char";
            serialize_bytes(&[u8]) "bytes";
            serialize_none() "Option";
            serialize_unit() "unit";
            serialize_unit_struct(&'static str) "unit struct";
            serialize_unit_variant(&'static str, u32, &'static str) "enum";
        }
        fn serialize_some<T: Serialize + ?Sized>(self, _: &T) -> Result<Self::Ok, CdrError> {
            Err(CdrError::Unsupported("Option"))
        }
        fn serialize_newtype_struct<T: Serialize + ?Sized>(
            self,
            _: &'static str,
            _: &T,
        ) -> Result<Self::Ok, CdrError> {
            Err(CdrError::Unsupported("newtype struct"))
        }
        fn serialize_newtype_variant<T: Serialize + ?Sized>(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: &T,
        ) -> Result<Self::Ok, CdrError> {
            Err(CdrError::Unsupported("enum"))
        }
        fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, CdrError> {
            Err(CdrError::Unsupported("sequence"))
        }
        fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, CdrError> {
            Err(CdrError::Unsupported("tuple"))
        }
        fn serialize_tuple_struct(
            self,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeTupleStruct, CdrError> {
            Err(CdrError::Unsupported("tuple struct"))
        }
        fn serialize_tuple_variant(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeTupleVariant, CdrError> {
            Err(CdrError::Unsupported("enum"))
        }
        fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, CdrError> {
            Err(CdrError::Unsupported("map"))
        }
        fn serialize_struct_variant(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeStructVariant, CdrError> {
            Err(CdrError::Unsupported("enum"))
        }
    };
}

impl<'a, 'b> ser::Serializer for &'a mut CdrWriter<'b> {
    type Ok = ();
    type Error = CdrError;
    type SerializeStruct = Self;
    refused_shapes!();

    fn serialize_bool(self, v: bool) -> Result<(), CdrError> {
        self.out.push(u8::from(v));
        Ok(())
    }
    fn serialize_i8(self, v: i8) -> Result<(), CdrError> {
        self.put(v.to_le_bytes());
        Ok(())
    }
    fn serialize_i16(self, v: i16) -> Result<(), CdrError> {
        self.put(v.to_le_bytes());
        Ok(())
    }
    fn serialize_i32(self, v: i32) -> Result<(), CdrError> {
        self.put(v.to_le_bytes());
        Ok(())
    }
    fn serialize_i64(self, v: i64) -> Result<(), CdrError> {
        self.put(v.to_le_bytes());
        Ok(())
    }
    fn serialize_u8(self, v: u8) -> Result<(), CdrError> {
        self.out.push(v);
        Ok(())
    }
    fn serialize_u16(self, v: u16) -> Result<(), CdrError> {
        self.put(v.to_le_bytes());
        Ok(())
    }
    fn serialize_u32(self, v: u32) -> Result<(), CdrError> {
        self.put(v.to_le_bytes());
        Ok(())
    }
    fn serialize_u64(self, v: u64) -> Result<(), CdrError> {
        self.put(v.to_le_bytes());
        Ok(())
    }
    fn serialize_f32(self, v: f32) -> Result<(), CdrError> {
        self.put(v.to_le_bytes());
        Ok(())
    }
    fn serialize_f64(self, v: f64) -> Result<(), CdrError> {
        self.put(v.to_le_bytes());
        Ok(())
    }
    /// A CDR string: its length with the terminating NUL (u32), the bytes, the NUL.
    fn serialize_str(self, v: &str) -> Result<(), CdrError> {
        let len = u32::try_from(v.len() + 1).map_err(|_| CdrError::Unsupported("huge string"))?;
        self.put(len.to_le_bytes());
        self.out.extend_from_slice(v.as_bytes());
        self.out.push(0);
        Ok(())
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self, CdrError> {
        Ok(self)
    }
}

impl SerializeStruct for &mut CdrWriter<'_> {
    type Ok = ();
    type Error = CdrError;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        _: &'static str,
        v: &T,
    ) -> Result<(), CdrError> {
        v.serialize(&mut **self)
    }
    fn end(self) -> Result<(), CdrError> {
        Ok(())
    }
}

/// A field's type as a ROS 2 message definition names it.
#[derive(Debug, Clone, PartialEq)]
enum Ty {
    /// `bool`, `uint64`, `float32`, `string`, …
    Primitive(&'static str),
    /// A nested message: its serde name and fields.
    Message(&'static str, Vec<(&'static str, Ty)>),
}

/// A serialiser that writes nothing and returns the type of what it was given.
struct TypeOf;

macro_rules! primitive {
    ($($f:ident($t:ty) $name:literal;)*) => {
        $(fn $f(self, _: $t) -> Result<Ty, CdrError> {
            Ok(Ty::Primitive($name))
        })*
    };
}

impl ser::Serializer for TypeOf {
    type Ok = Ty;
    type Error = CdrError;
    type SerializeStruct = Fields;
    refused_shapes!();
    primitive! {
        serialize_bool(bool) "bool";
        serialize_i8(i8) "int8";
        serialize_i16(i16) "int16";
        serialize_i32(i32) "int32";
        serialize_i64(i64) "int64";
        serialize_u8(u8) "uint8";
        serialize_u16(u16) "uint16";
        serialize_u32(u32) "uint32";
        serialize_u64(u64) "uint64";
        serialize_f32(f32) "float32";
        serialize_f64(f64) "float64";
        serialize_str(&str) "string";
    }
    fn serialize_struct(self, name: &'static str, len: usize) -> Result<Fields, CdrError> {
        Ok(Fields(name, Vec::with_capacity(len)))
    }
}

struct Fields(&'static str, Vec<(&'static str, Ty)>);

impl SerializeStruct for Fields {
    type Ok = Ty;
    type Error = CdrError;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        v: &T,
    ) -> Result<(), CdrError> {
        self.1.push((key, v.serialize(TypeOf)?));
        Ok(())
    }
    fn end(self) -> Result<Ty, CdrError> {
        Ok(Ty::Message(self.0, self.1))
    }
}

/// The ROS 2 package of every BatWing message definition.
pub const PACKAGE: &str = "batwing";

/// A serde struct name as a message name: `TelemetryJson` → `Telemetry`.
fn message_name(serde_name: &str) -> &str {
    serde_name.strip_suffix("Json").unwrap_or(serde_name)
}

/// The schema name of a message: `batwing/msg/Telemetry`.
pub fn schema_name(serde_name: &str) -> String {
    format!("{PACKAGE}/msg/{}", message_name(serde_name))
}

/// The first line of a JSON Schema property's description, as a one-line comment.
fn comment(props: Option<&Value>, field: &str) -> String {
    props
        .and_then(|p| p[field]["description"].as_str())
        .and_then(|d| d.lines().next())
        .map_or(String::new(), |d| format!("  # {d}"))
}

/// A message's fields: (name, type).
type FieldList = [(&'static str, Ty)];

/// A nested message still to describe: its serde name, fields and JSON Schema properties.
type Pending<'a> = (&'static str, &'a FieldList, Option<&'a Value>);

/// Appends one message's field lines to `out` and queues its nested messages on `nested`.
fn fields_of<'a>(
    fields: &'a FieldList,
    props: Option<&'a Value>,
    out: &mut String,
    nested: &mut Vec<Pending<'a>>,
) {
    for (field, ty) in fields {
        let c = comment(props, field);
        match ty {
            Ty::Primitive(t) => out.push_str(&format!("{t} {field}{c}\n")),
            Ty::Message(name, sub) => {
                let msg = message_name(name);
                out.push_str(&format!("{PACKAGE}/{msg} {field}{c}\n"));
                let sub_props = props.and_then(|p| p[*field].get("properties"));
                if !nested.iter().any(|(n, _, _)| n == name) {
                    nested.push((name, sub, sub_props));
                }
            }
        }
    }
}

/// The ROS 2 message definition (`ros2msg` schema) of `sample`'s type, with the field
/// descriptions of its JSON Schema `json_schema` as comments; nested messages follow after
/// the standard `===` separator and a `MSG: batwing/<Name>` line. Returns (schema name,
/// definition), e.g. (`batwing/msg/Telemetry`, `uint64 local_seq  # …`).
pub fn ros2msg<T: Serialize>(
    sample: &T,
    json_schema: &Value,
) -> Result<(String, String), CdrError> {
    let Ty::Message(name, fields) = sample.serialize(TypeOf)? else {
        return Err(CdrError::Unsupported("a message that is not a struct"));
    };
    let mut text = String::new();
    let mut nested = Vec::new();
    fields_of(
        &fields,
        json_schema.get("properties"),
        &mut text,
        &mut nested,
    );
    let mut i = 0;
    while i < nested.len() {
        let (sub, sub_fields, sub_props) = nested[i];
        text.push_str(&"=".repeat(80));
        text.push_str(&format!("\nMSG: {PACKAGE}/{}\n", message_name(sub)));
        fields_of(sub_fields, sub_props, &mut text, &mut nested);
        i += 1;
    }
    Ok((schema_name(name), text))
}

/// A parsed ROS 2 message definition (as [`ros2msg`] writes it): the fields of the top
/// message and of each nested one, to decode CDR messages back into JSON values.
#[derive(Debug, Clone)]
pub struct Definition {
    /// (message name, its fields as (type, name)); the first is the top message.
    messages: Vec<(String, Vec<(String, String)>)>,
}

impl Definition {
    /// Parses a definition: `type name` lines (`#` starts a comment), nested messages after
    /// a line of `=` and a `MSG: package/Name` line.
    pub fn parse(text: &str) -> Result<Self, CdrError> {
        let mut messages = vec![(String::new(), Vec::new())];
        for line in text.lines() {
            let line = line.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            if line.len() >= 3 && line.chars().all(|c| c == '=') {
                messages.push((String::new(), Vec::new()));
            } else if let Some(name) = line.strip_prefix("MSG:") {
                if let Some(last) = messages.last_mut() {
                    last.0 = name.trim().to_string();
                }
            } else {
                let mut it = line.split_whitespace();
                let (Some(ty), Some(name), None) = (it.next(), it.next(), it.next()) else {
                    return Err(CdrError::Custom(format!("not a field: {line:?}")));
                };
                if let Some(last) = messages.last_mut() {
                    last.1.push((ty.to_string(), name.to_string()));
                }
            }
        }
        Ok(Self { messages })
    }

    /// Decodes one CDR message (with its encapsulation header) into a JSON object.
    pub fn decode(&self, data: &[u8]) -> Result<Value, CdrError> {
        if data.get(..2) != Some(&CDR_LE[..2]) {
            return Err(CdrError::Custom("not a little-endian CDR message".into()));
        }
        let mut r = CdrReader {
            data,
            at: CDR_LE.len(),
        };
        self.message(0, &mut r, 0)
    }

    fn message(
        &self,
        index: usize,
        r: &mut CdrReader<'_>,
        depth: usize,
    ) -> Result<Value, CdrError> {
        if depth > 8 {
            return Err(CdrError::Custom("messages nested too deep".into()));
        }
        let mut out = serde_json::Map::new();
        for (ty, name) in &self.messages[index].1 {
            let v = match self.messages.iter().position(|(n, _)| n == ty) {
                Some(i) if i > 0 => self.message(i, r, depth + 1)?,
                _ => r.primitive(ty)?,
            };
            out.insert(name.clone(), v);
        }
        Ok(Value::Object(out))
    }
}

/// Reads CDR primitives, each aligned to its size after the encapsulation header.
struct CdrReader<'a> {
    data: &'a [u8],
    at: usize,
}

impl CdrReader<'_> {
    fn take<const N: usize>(&mut self) -> Result<[u8; N], CdrError> {
        let start = self.at + (N - (self.at - CDR_LE.len()) % N) % N;
        let bytes = self
            .data
            .get(start..start + N)
            .ok_or_else(|| CdrError::Custom("message ends early".into()))?;
        self.at = start + N;
        let mut b = [0u8; N];
        b.copy_from_slice(bytes);
        Ok(b)
    }

    fn primitive(&mut self, ty: &str) -> Result<Value, CdrError> {
        Ok(match ty {
            "bool" => Value::from(self.take::<1>()?[0] != 0),
            "uint8" | "byte" | "char" => Value::from(self.take::<1>()?[0]),
            "int8" => Value::from(i8::from_le_bytes(self.take()?)),
            "uint16" => Value::from(u16::from_le_bytes(self.take()?)),
            "int16" => Value::from(i16::from_le_bytes(self.take()?)),
            "uint32" => Value::from(u32::from_le_bytes(self.take()?)),
            "int32" => Value::from(i32::from_le_bytes(self.take()?)),
            "uint64" => Value::from(u64::from_le_bytes(self.take()?)),
            "int64" => Value::from(i64::from_le_bytes(self.take()?)),
            // Through its shortest decimal, so that an f32 reads as the JSON form prints it.
            "float32" => {
                let v = f32::from_le_bytes(self.take()?);
                v.to_string()
                    .parse::<f64>()
                    .map_or(Value::Null, Value::from)
            }
            "float64" => Value::from(f64::from_le_bytes(self.take()?)),
            "string" => {
                let len = u32::from_le_bytes(self.take()?) as usize;
                let bytes = self
                    .data
                    .get(self.at..self.at + len)
                    .ok_or_else(|| CdrError::Custom("string ends early".into()))?;
                self.at += len;
                let text = bytes.strip_suffix(&[0]).unwrap_or(bytes);
                Value::from(String::from_utf8_lossy(text).into_owned())
            }
            other => return Err(CdrError::Custom(format!("type {other} is not supported"))),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Serialize;

    #[derive(Serialize)]
    struct Inner {
        a: f32,
        b: u8,
    }

    #[derive(Serialize)]
    struct Outer {
        flag: bool,
        big: u64,
        name: String,
        inner: Inner,
        small: u16,
    }

    fn outer() -> Outer {
        Outer {
            flag: true,
            big: 0x0102_0304_0506_0708,
            name: "ab".into(),
            inner: Inner { a: 1.0, b: 9 },
            small: 3,
        }
    }

    #[test]
    fn fields_are_aligned_to_their_size_after_the_header() {
        let mut out = Vec::new();
        to_cdr(&outer(), &mut out).unwrap();
        let mut want = CDR_LE.to_vec();
        want.push(1); // flag at 0
        want.extend([0; 7]); // big aligned to 8
        want.extend(0x0102_0304_0506_0708u64.to_le_bytes());
        want.extend(3u32.to_le_bytes()); // "ab" + NUL
        want.extend(b"ab\0");
        want.push(0); // a aligned to 4 (offset 23 → 24)
        want.extend(1.0f32.to_le_bytes());
        want.push(9);
        want.push(0); // small aligned to 2
        want.extend(3u16.to_le_bytes());
        assert_eq!(out, want);
    }

    #[test]
    fn the_definition_names_every_field_in_order_with_nested_messages() {
        let schema = serde_json::json!({"properties": {
            "big": {"description": "A big number, ns.\nMore."},
            "inner": {"properties": {"a": {"description": "Angle, rad."}}}
        }});
        let (name, text) = ros2msg(&outer(), &schema).unwrap();
        assert_eq!(name, "batwing/msg/Outer");
        let want = format!(
            "bool flag\nuint64 big  # A big number, ns.\nstring name\nbatwing/Inner inner\n\
             uint16 small\n{}\nMSG: batwing/Inner\nfloat32 a  # Angle, rad.\nuint8 b\n",
            "=".repeat(80)
        );
        assert_eq!(text, want);
    }

    #[test]
    fn a_message_decodes_back_through_its_definition() {
        let mut out = Vec::new();
        to_cdr(&outer(), &mut out).unwrap();
        let (_, text) = ros2msg(&outer(), &Value::Null).unwrap();
        let v = Definition::parse(&text).unwrap().decode(&out).unwrap();
        let want = serde_json::json!({"flag": true, "big": 0x0102_0304_0506_0708u64,
            "name": "ab", "inner": {"a": 1.0, "b": 9}, "small": 3});
        assert_eq!(v, want);
        let e = Definition::parse(&text)
            .unwrap()
            .decode(&out[..10])
            .unwrap_err();
        assert!(e.to_string().contains("ends early"), "{e}");
    }

    #[test]
    fn shapes_without_a_cdr_form_are_refused() {
        #[derive(Serialize)]
        struct WithOption {
            x: Option<u8>,
        }
        let e = to_cdr(&WithOption { x: Some(1) }, &mut Vec::new()).unwrap_err();
        assert!(e.to_string().contains("Option"), "{e}");
        let e = ros2msg(&vec![1u8], &Value::Null).unwrap_err();
        assert!(e.to_string().contains("sequence"), "{e}");
    }
}
