//! Errors of the kernel: bad input, which says where and what, and broken invariants.
//!
//! The kernel never panics on any input: everything a caller can send that has no answer
//! comes back as [`GeomError::InvalidInput`] with its [`Location`], and an invariant that
//! fails in release builds comes back as [`GeomError::Internal`].

use std::fmt;

/// Where in the input a problem is: operand, polygon, ring and vertex indices.
///
/// `operand` is the position of the operand in the call (0 = subject, 1 = clip for the
/// binary operations; the position in the list for `union_all`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Location {
    pub operand: usize,
    pub polygon: Option<usize>,
    pub ring: Option<usize>,
    pub vertex: Option<usize>,
}

impl Location {
    /// The location of a whole operand.
    pub fn operand(operand: usize) -> Self {
        Location {
            operand,
            ..Location::default()
        }
    }

    /// The location of one ring of one polygon.
    pub fn ring(operand: usize, polygon: usize, ring: usize) -> Self {
        Location {
            operand,
            polygon: Some(polygon),
            ring: Some(ring),
            vertex: None,
        }
    }

    /// The same location narrowed to one vertex of its ring.
    pub fn with_vertex(self, vertex: usize) -> Self {
        Location {
            vertex: Some(vertex),
            ..self
        }
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "operand {}", self.operand)?;
        if let Some(p) = self.polygon {
            write!(f, ", polygon {p}")?;
        }
        if let Some(r) = self.ring {
            write!(f, ", ring {r}")?;
        }
        if let Some(v) = self.vertex {
            write!(f, ", vertex {v}")?;
        }
        Ok(())
    }
}

/// What can go wrong in the kernel.
#[derive(Debug, Clone, PartialEq)]
pub enum GeomError {
    /// The input has no answer: `reason` says what, `location` where.
    InvalidInput { location: Location, reason: String },
    /// A kernel invariant failed; this is a bug in geom, never the caller's fault.
    Internal(String),
}

impl GeomError {
    pub(crate) fn invalid(location: Location, reason: impl Into<String>) -> Self {
        GeomError::InvalidInput {
            location,
            reason: reason.into(),
        }
    }
}

impl fmt::Display for GeomError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GeomError::InvalidInput { location, reason } => write!(f, "{location}: {reason}"),
            GeomError::Internal(msg) => write!(f, "internal kernel error: {msg}"),
        }
    }
}

impl std::error::Error for GeomError {}

/// Result alias of the kernel.
pub type Result<T> = std::result::Result<T, GeomError>;
