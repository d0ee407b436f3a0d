//! Saved FMU states (`fmi2GetFMUstate` and friends) and their serialized form.
//!
//! A saved state is a boxed copy of the model plus the layer's own fields. Serialized, it is an
//! envelope around the postcard encoding of that copy:
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `FMI2STAT` |
//! | 4 | format version, little-endian u32 (now 1) |
//! | 2 + n | GUID length (u16 LE) and GUID (the FMU's interface) |
//! | 8 + p | payload length (u64 LE) and payload |
//! | 8 | FNV-1a 64 checksum of everything before it |
//!
//! Deserialization checks every field, the exact total size and the checksum before it decodes
//! the payload, and then lets the model check the decoded values: a corrupt or foreign buffer is
//! an `fmi2Error` with a message, never undefined behaviour.

use serde::{Deserialize, Serialize};

use crate::model::Fmi2Model;
use crate::state::State;

/// The magic bytes at the start of a serialized state.
pub const MAGIC: &[u8; 8] = b"FMI2STAT";
/// The format version written and accepted.
pub const FORMAT_VERSION: u32 = 1;

/// The layer's part of a saved state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LayerSnapshot {
    /// State-machine state.
    pub state: State,
    /// Current time.
    pub time: f64,
    /// Start time of the experiment.
    pub start_time: f64,
    /// Stop time, if defined.
    pub stop_time: Option<f64>,
    /// Whether the last step was discarded and the model asked to terminate.
    pub terminate_requested: bool,
    /// Whether the instance is a Model Exchange instance.
    pub model_exchange: bool,
}

/// A saved FMU state: what `fmi2FMUstate` points to (`repr(C)`, tag first).
#[derive(Clone, Debug)]
#[repr(C)]
pub struct SavedState<M> {
    /// Tag that identifies a pointer as a saved state of this model type.
    pub(crate) tag: u64,
    /// The model.
    pub model: M,
    /// The layer's fields.
    pub layer: LayerSnapshot,
    /// The serialized bytes, computed at the first `fmi2SerializedFMUstateSize`.
    pub(crate) serialized: Option<Vec<u8>>,
}

#[derive(Serialize)]
struct PayloadRef<'a, M> {
    model: &'a M,
    layer: &'a LayerSnapshot,
}

#[derive(Deserialize)]
struct Payload<M> {
    model: M,
    layer: LayerSnapshot,
}

/// FNV-1a, 64 bit.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        hash ^= u64::from(b);
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
    hash
}

/// Serializes a saved state for the FMU with `guid`.
pub fn serialize<M: Fmi2Model>(
    model: &M,
    layer: &LayerSnapshot,
    guid: &str,
) -> Result<Vec<u8>, String> {
    let payload = postcard::to_allocvec(&PayloadRef { model, layer })
        .map_err(|e| format!("cannot encode the FMU state: {e}"))?;
    let guid_len = u16::try_from(guid.len()).map_err(|_| "GUID too long".to_string())?;
    let mut out = Vec::with_capacity(8 + 4 + 2 + guid.len() + 8 + payload.len() + 8);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&guid_len.to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&payload);
    let checksum = fnv1a64(&out);
    out.extend_from_slice(&checksum.to_le_bytes());
    Ok(out)
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        let end = self
            .at
            .checked_add(n)
            .filter(|&end| end <= self.bytes.len())
            .ok_or_else(|| {
                format!(
                    "serialized FMU state truncated: {what} needs {n} bytes at offset {}, buffer has {}",
                    self.at,
                    self.bytes.len()
                )
            })?;
        let slice = &self.bytes[self.at..end];
        self.at = end;
        Ok(slice)
    }

    fn array<const N: usize>(&mut self, what: &str) -> Result<[u8; N], String> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.take(N, what)?);
        Ok(a)
    }
}

/// Checks and decodes a serialized state for the FMU with `guid`.
pub fn deserialize<M: Fmi2Model>(bytes: &[u8], guid: &str) -> Result<(M, LayerSnapshot), String> {
    let mut r = Reader { bytes, at: 0 };
    if r.take(8, "magic")? != MAGIC {
        return Err("not a serialized FMU state of this layer (wrong magic bytes)".into());
    }
    let version = u32::from_le_bytes(r.array::<4>("format version")?);
    if version != FORMAT_VERSION {
        return Err(format!(
            "serialized FMU state has format version {version}, this FMU reads version {FORMAT_VERSION}"
        ));
    }
    let guid_len = u16::from_le_bytes(r.array::<2>("GUID length")?) as usize;
    let state_guid = r.take(guid_len, "GUID")?;
    if state_guid != guid.as_bytes() {
        return Err(format!(
            "serialized FMU state belongs to GUID {}, this FMU is {guid}",
            String::from_utf8_lossy(state_guid)
        ));
    }
    let payload_len = u64::from_le_bytes(r.array::<8>("payload length")?);
    let payload_len = usize::try_from(payload_len).map_err(|_| "payload length too large")?;
    let payload = r.take(payload_len, "payload")?;
    let body_end = r.at;
    let checksum = u64::from_le_bytes(r.array::<8>("checksum")?);
    if r.at != bytes.len() {
        return Err(format!(
            "serialized FMU state has {} bytes, its header says {}",
            bytes.len(),
            r.at
        ));
    }
    if fnv1a64(&bytes[..body_end]) != checksum {
        return Err("serialized FMU state is corrupt (checksum mismatch)".into());
    }
    let decoded: Payload<M> = postcard::from_bytes(payload)
        .map_err(|e| format!("serialized FMU state cannot be decoded: {e}"))?;
    decoded
        .model
        .check_restored()
        .map_err(|e| format!("serialized FMU state holds an invalid model: {e}"))?;
    if !decoded.layer.time.is_finite()
        || !decoded.layer.start_time.is_finite()
        || decoded.layer.stop_time.is_some_and(|t| !t.is_finite())
    {
        return Err("serialized FMU state holds a non-finite time".into());
    }
    Ok((decoded.model, decoded.layer))
}
