//! The byte form of a saved FMU state and the checks a state gets before an instance takes
//! it. A serialised state is the model's 8-byte tag, the layout version as a little-endian
//! u32, then the postcard encoding of the state. Every field is checked as a host's value
//! would be; a refusal names the field.

use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::error::FmuError;
use crate::model::{Model, ModelInfo};
use crate::variable::Access;

/// Length of the header: tag and version.
const HEADER: usize = 12;

/// Serialises `value` behind the tag and version of `info`.
pub fn encode<T: Serialize>(info: &ModelInfo, value: &T) -> Vec<u8> {
    let mut out = info.state_tag.to_vec();
    out.extend_from_slice(&info.state_version.to_le_bytes());
    out.extend(postcard::to_stdvec(value).expect("an FMU state encodes"));
    out
}

/// Deserialises, refusing a wrong tag, version or length.
pub fn decode<T: DeserializeOwned>(info: &ModelInfo, bytes: &[u8]) -> Result<T, FmuError> {
    if bytes.len() < HEADER {
        return Err(FmuError::BadState(format!(
            "{} bytes is too short",
            bytes.len()
        )));
    }
    if &bytes[..8] != info.state_tag {
        return Err(FmuError::BadState(format!(
            "not a {} state (wrong tag)",
            info.name
        )));
    }
    let version = u32::from_le_bytes(bytes[8..HEADER].try_into().expect("4 bytes"));
    if version != info.state_version {
        return Err(FmuError::BadState(format!(
            "version {version}, this FMU reads version {}",
            info.state_version
        )));
    }
    let (value, rest): (T, &[u8]) = postcard::take_from_bytes(&bytes[HEADER..])
        .map_err(|e| FmuError::BadState(format!("cannot decode: {e}")))?;
    if !rest.is_empty() {
        return Err(FmuError::BadState(format!("{} bytes too many", rest.len())));
    }
    Ok(value)
}

/// Refuses the field `field` of a saved state, saying why.
pub fn refuse(field: &str, why: impl std::fmt::Display) -> FmuError {
    FmuError::BadState(format!("{field}: {why}"))
}

/// Checks that `value`, the field `field` of a saved state, is finite.
pub fn finite(field: &str, value: f64) -> Result<(), FmuError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(refuse(field, format_args!("{value} is not finite")))
    }
}

/// The one check of a time an instance may hold, `name` naming it (`time` of fmi2SetTime, a
/// saved state's time): finite, not before the start time `start_time` (s), and small
/// enough that a step of `resolution` (s, the model's [`Model::time_resolution`]) still
/// advances it (t + resolution > t).
pub fn check_time(name: &str, time: f64, start_time: f64, resolution: f64) -> Result<(), FmuError> {
    let allowed = if !time.is_finite() {
        "finite".to_string()
    } else if time < start_time {
        format!("not before the start time {start_time} s")
    } else if time + resolution <= time {
        format!("small enough that a step of {resolution} s advances it (here t + h = t)")
    } else {
        return Ok(());
    };
    Err(FmuError::out_of_range(name, time, allowed))
}

/// How far past the stop time `stop` (s) a Co-Simulation step may end, s: rounding of the
/// communication points, 1e-9 relative (absolute below 1 s).
pub fn stop_tolerance(stop: f64) -> f64 {
    1e-9 * stop.abs().max(1.0)
}

/// Checks saved inputs, the field `field`: every input against its row of the variable
/// table, then the model's own check.
pub fn check_inputs<M: Model>(field: &str, inputs: &M::Inputs) -> Result<(), FmuError> {
    for v in M::variables() {
        if let Access::Input { get, .. } = v.access {
            v.check_value(get(inputs))
                .map_err(|e| refuse(&format!("{field}.{}", v.name), e))?;
        }
    }
    M::check_inputs(inputs).map_err(|e| refuse(field, e))
}
