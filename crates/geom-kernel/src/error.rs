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

    /// The polygon, ring and vertex indices, by name (the names the FFI passes them by).
    ///
    /// # Examples
    /// ```
    /// use geom_kernel::Location;
    /// let here = Location::ring(1, 0, 2).with_vertex(5);
    /// assert_eq!(
    ///     here.indices(),
    ///     [("polygon", Some(0)), ("ring", Some(2)), ("vertex", Some(5))]
    /// );
    /// ```
    pub fn indices(&self) -> [(&'static str, Option<usize>); 3] {
        [
            ("polygon", self.polygon),
            ("ring", self.ring),
            ("vertex", self.vertex),
        ]
    }

    /// The same location narrowed to one vertex of its ring.
    pub fn with_vertex(self, vertex: usize) -> Self {
        Location {
            vertex: Some(vertex),
            ..self
        }
    }
}

/// What is wrong with an input, as a value a caller can match on (the FFI passes its
/// [`name`](ErrorKind::name) to Python, which formats the message).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ErrorKind {
    /// `grid_size` is not a positive finite number; the location is meaningless.
    GridSize,
    /// A coordinate is NaN or infinite.
    NonFinite,
    /// A coordinate is beyond the integer grid's capacity.
    TooLarge,
    /// The offsets do not describe rings and polygons of the coordinates.
    Layout,
    /// The coordinates' magnitudes span more than exact float64 predicates can scale
    /// into range (the validator's `2^930`).
    TooWide,
    /// A flattening tolerance is not a positive finite number; the location is
    /// meaningless.
    Tolerance,
}

impl ErrorKind {
    /// The kind's name across the FFI and in every front-end: `snake_case`.
    ///
    /// # Examples
    /// ```
    /// use geom_kernel::ErrorKind;
    /// assert_eq!(ErrorKind::NonFinite.name(), "non_finite");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            ErrorKind::GridSize => "grid_size",
            ErrorKind::NonFinite => "non_finite",
            ErrorKind::TooLarge => "too_large",
            ErrorKind::Layout => "layout",
            ErrorKind::TooWide => "too_wide",
            ErrorKind::Tolerance => "tolerance",
        }
    }
}

/// What can go wrong in the kernel.
#[derive(Debug, Clone, PartialEq)]
pub enum GeomError {
    /// The input has no answer: `kind` and `reason` say what, `location` where.
    InvalidInput {
        kind: ErrorKind,
        location: Location,
        reason: String,
    },
    /// A kernel invariant failed; this is a bug in geom, never the caller's fault.
    Internal(String),
}

impl GeomError {
    pub(crate) fn invalid(kind: ErrorKind, location: Location, reason: impl Into<String>) -> Self {
        GeomError::InvalidInput {
            kind,
            location,
            reason: reason.into(),
        }
    }
}

impl fmt::Display for GeomError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            // For Rust callers only: across the FFI the fields travel and Python formats them.
            GeomError::InvalidInput {
                kind: ErrorKind::GridSize,
                reason,
                ..
            } => write!(f, "{reason}"),
            GeomError::InvalidInput {
                location, reason, ..
            } => {
                write!(f, "operand {}", location.operand)?;
                for (name, value) in location.indices() {
                    if let Some(v) = value {
                        write!(f, ", {name} {v}")?;
                    }
                }
                write!(f, ": {reason}")
            }
            GeomError::Internal(msg) => write!(f, "internal kernel error: {msg}"),
        }
    }
}

impl std::error::Error for GeomError {}

/// Result alias of the kernel.
pub type Result<T> = std::result::Result<T, GeomError>;
