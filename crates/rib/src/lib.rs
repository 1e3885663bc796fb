//! A reader for the RenderMan Interface Bytestream (ASCII RIB, RISpec 3.2 appendix C):
//! the requests an animation needs, read one frame at a time.
//!
//! Stages, one file each:
//! - [`lexer`] — bytes to tokens (numbers, strings, `[`, `]`, request names), with locations;
//! - [`param`] — `Declare` and inline declarations (`"uniform float Kd"`), typed parameter lists;
//! - [`request`] — one request: its name and arguments checked into a [`Request`];
//! - [`reader`] — the request stream of a file, `ReadArchive` expanded in place (search path,
//!   depth limit, cycle detection);
//! - [`frame`] — the graphics state machine: options, the camera, and one `FrameBegin …
//!   FrameEnd` world at a time as a plain [`Frame`] (attributes, transforms, shaders with their
//!   parameter lists, lights, geometry);
//! - [`diag`] — located errors and warnings (`file:line:col`), rendered with
//!   `codespan-reporting` through the shading language's excerpts.
//!
//! This crate knows nothing of the renderer: the content layer (`scenes::rib`) turns a
//! [`Frame`] into the engine's scene.
//!
//! Architecture invariant: the reader streams. It holds one request's arguments and one
//! frame's world at a time, never the file, so a 1000-frame animation is read in constant
//! memory; every size is bounded by the limits below, and any input — truncated, binary,
//! garbage — ends in `Ok` or a located [`RibError`], never a panic or a hang.

pub mod diag;
pub mod frame;
pub mod lexer;
pub mod param;
pub mod reader;
pub mod request;

pub use diag::{Location, RibError, Warning};
pub use frame::{Attributes, Frame, FrameReader, LightItem, Options, Primitive, ShaderCall, World};
pub use param::{Class, Declaration, Param, ParamList, Type, Values};
pub use reader::RibReader;
pub use request::{BasisMatrix, Geometry, Request};

/// Largest RIB file read (checked before reading).
pub const MAX_FILE_BYTES: u64 = 1 << 31;
/// Longest request name or string token, in bytes.
pub const MAX_TOKEN_BYTES: usize = 1 << 16;
/// Most values in one `[ … ]` array.
pub const MAX_ARRAY_VALUES: usize = 1 << 24;
/// Most arguments (numbers, strings, arrays) of one request.
pub const MAX_ARGUMENTS: usize = 1 << 12;
/// Deepest `ReadArchive` nesting.
pub const MAX_ARCHIVE_DEPTH: usize = 16;
/// Most numbers and strings in one frame's world (all its requests' arguments together).
pub const MAX_FRAME_VALUES: usize = 1 << 26;
/// Deepest `AttributeBegin` / `TransformBegin` nesting.
pub const MAX_NESTING: usize = 1 << 10;
/// Most distinct request names that are not RIB requests: beyond it the input is not RIB.
pub const MAX_UNKNOWN_NAMES: usize = 64;
/// Most requests (in all) whose names are not RIB requests: beyond it the input is not RIB.
pub const MAX_UNKNOWN_REQUESTS: usize = 1 << 12;
/// Most distinct warnings kept (the last one says more were not shown).
pub const MAX_WARNINGS: usize = 256;
/// Most names `Declare` may declare.
pub const MAX_DECLARATIONS: usize = 1 << 16;
