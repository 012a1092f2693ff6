//! The C interface of include/elsync_follower.h: every struct is caller-allocated, nothing
//! is allocated here. Functions return 0 or a negative `ELSYNC_E_*` code.

use crate::{Message, Output, State, IN_DEGREE};
use elsync_follower::message::DecodeError;

/// A pointer argument was null.
pub const NULL_POINTER: i32 = -6;
/// `elsync_message_decode`: not `ELSYNC_MESSAGE_BYTES` bytes.
pub const WRONG_LENGTH: i32 = -7;
/// `elsync_message_decode`: another layout number.
pub const WRONG_LAYOUT: i32 = -8;

/// Writes the state before the first sample into `*state`.
///
/// # Safety
/// `state` is null or points to writable memory for one `ElsyncState`.
#[no_mangle]
pub unsafe extern "C" fn elsync_init(state: *mut State) -> i32 {
    // SAFETY: the caller's contract.
    match unsafe { state.as_mut() } {
        Some(s) => {
            *s = crate::initial_state();
            0
        }
        None => NULL_POINTER,
    }
}

/// One step (see [`crate::step`]); `q` points to 2 doubles, `inbox` to `ELSYNC_IN_DEGREE`
/// messages (may be null when it is 0), `leader` to one, `out` receives the output.
///
/// # Safety
/// Each pointer is null or valid for the number of elements said above.
#[no_mangle]
pub unsafe extern "C" fn elsync_step(
    state: *mut State,
    t_k: f64,
    q: *const f64,
    inbox: *const Message,
    leader: *const Message,
    out: *mut Output,
) -> i32 {
    if q.is_null() || (IN_DEGREE > 0 && inbox.is_null()) {
        return NULL_POINTER;
    }
    // SAFETY: the caller's contract; q and inbox are non-null here.
    let (state, leader, out) = unsafe { (state.as_mut(), leader.as_ref(), out.as_mut()) };
    let (Some(state), Some(leader), Some(out)) = (state, leader, out) else {
        return NULL_POINTER;
    };
    // SAFETY: as above.
    let q = unsafe { [*q, *q.add(1)] };
    // SAFETY: as above (the closure is not called when IN_DEGREE is 0).
    let inbox: [Message; IN_DEGREE] = core::array::from_fn(|k| unsafe { *inbox.add(k) });
    match crate::step(state, t_k, q, &inbox, leader) {
        Ok(o) => {
            *out = o;
            0
        }
        Err(e) => e.code(),
    }
}

/// Writes the `ELSYNC_MESSAGE_BYTES` bytes of `*message` to `bytes`.
///
/// # Safety
/// `message` is null or valid; `bytes` is null or valid for `ELSYNC_MESSAGE_BYTES` bytes.
#[no_mangle]
pub unsafe extern "C" fn elsync_message_encode(message: *const Message, bytes: *mut u8) -> i32 {
    // SAFETY: the caller's contract.
    let Some(m) = (unsafe { message.as_ref() }) else {
        return NULL_POINTER;
    };
    if bytes.is_null() {
        return NULL_POINTER;
    }
    let encoded = m.encode();
    // SAFETY: the caller's contract; the regions cannot overlap (one is a local).
    unsafe { core::ptr::copy_nonoverlapping(encoded.as_ptr(), bytes, encoded.len()) };
    0
}

/// Reads a message from `len` bytes at `bytes` into `*message`.
///
/// # Safety
/// `bytes` is null or valid for `len` bytes; `message` is null or writable.
#[no_mangle]
pub unsafe extern "C" fn elsync_message_decode(
    bytes: *const u8,
    len: usize,
    message: *mut Message,
) -> i32 {
    // SAFETY: the caller's contract.
    let Some(m) = (unsafe { message.as_mut() }) else {
        return NULL_POINTER;
    };
    if bytes.is_null() {
        return NULL_POINTER;
    }
    // SAFETY: the caller's contract.
    let bytes = unsafe { core::slice::from_raw_parts(bytes, len) };
    match Message::decode(bytes) {
        Ok(d) => {
            *m = d;
            0
        }
        Err(DecodeError::WrongLength { .. }) => WRONG_LENGTH,
        Err(DecodeError::WrongLayout { .. }) => WRONG_LAYOUT,
    }
}

/// `sizeof` of the three structs the header declares, `which` = 0 state, 1 message, 2 output
/// (the header's layout is checked against these by tests/golden.c); 0 for another `which`.
#[no_mangle]
pub extern "C" fn elsync_sizeof(which: u32) -> usize {
    match which {
        0 => core::mem::size_of::<State>(),
        1 => core::mem::size_of::<Message>(),
        2 => core::mem::size_of::<Output>(),
        _ => 0,
    }
}
