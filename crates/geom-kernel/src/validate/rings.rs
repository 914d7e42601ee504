//! The rings as the validator reads them: non-finite coordinates, too few distinct
//! points, unclosed rings (on request), area and RFC 7946 winding, each ring's own check.

use super::exact::{area_sign, Scale, P};
use super::{Problem, ProblemKind};
use crate::error::{ErrorKind, GeomError, Location, Result};
use crate::layout::RingsView;
use crate::overlay::show;
use std::cmp::Ordering;

/// One ring, cleaned: consecutive repeats and the closing point dropped.
pub(crate) struct Ring {
    /// Scaled points, at least 3, no two consecutive equal (also not last and first).
    pub pts: Vec<P>,
    /// Index in the input ring of each point.
    pub source: Vec<usize>,
    pub polygon: usize,
    pub ring: usize,
    /// Bounding box `[min x, min y, max x, max y]` of `pts`.
    pub bbox: [f64; 4],
}

impl Ring {
    /// The input vertex index of point `i` of the ring (modulo its length).
    pub fn vertex(&self, i: usize) -> usize {
        self.source[i % self.pts.len()]
    }

    pub fn len(&self) -> usize {
        self.pts.len()
    }

    pub fn point(&self, i: usize) -> P {
        self.pts[i % self.pts.len()]
    }
}

/// What reading the rings found: the rings fit for the geometric checks (ring by ring,
/// input order) and the scale they are in.
pub(crate) struct Read {
    pub rings: Vec<Ring>,
    pub scale: Scale,
}

/// The smallest and largest nonzero magnitude among the finite coordinates.
fn magnitudes(view: &RingsView<'_>) -> (f64, f64) {
    let (mut min, mut max) = (f64::INFINITY, 0.0f64);
    for v in view.coords.iter().flatten() {
        let a = v.abs();
        if a.is_finite() && a != 0.0 {
            min = min.min(a);
            max = max.max(a);
        }
    }
    (min, max)
}

/// Reads every ring, pushing the problems each has on its own onto `problems`.
pub(crate) fn read(
    view: &RingsView<'_>,
    rfc7946: bool,
    require_closed: bool,
    problems: &mut Vec<Problem>,
) -> Result<Read> {
    let (min, max) = magnitudes(view);
    let scale = Scale::fit(min, max).ok_or_else(|| {
        GeomError::invalid(
            ErrorKind::TooWide,
            Location::operand(0),
            format!(
                "coordinates span {} to {}, more than 2^930 apart: too wide for exact \
                 float64 predicates",
                show(min),
                show(max)
            ),
        )
    })?;
    let mut rings = Vec::new();
    for (polygon, ring, coords) in view.rings(0)? {
        let mut problem = |kind, vertex: Option<usize>, point, reason: String| {
            problems.push(Problem {
                kind,
                polygon,
                ring: Some(ring),
                vertex,
                point,
                reason,
            })
        };
        let mut finite = true;
        for (v, &[x, y]) in coords.iter().enumerate() {
            if !(x.is_finite() && y.is_finite()) {
                problem(
                    ProblemKind::NonFinite,
                    Some(v),
                    None,
                    format!("non-finite coordinate ({}, {})", show(x), show(y)),
                );
                finite = false;
            }
        }
        if !finite {
            continue;
        }
        if require_closed && coords.len() > 1 && coords.first() != coords.last() {
            problem(
                ProblemKind::NotClosed,
                Some(coords.len() - 1),
                coords.last().copied(),
                "ring is not closed: its last position differs from its first".into(),
            );
        }
        let mut pts: Vec<P> = Vec::with_capacity(coords.len());
        let mut source = Vec::with_capacity(coords.len());
        for (v, &c) in coords.iter().enumerate() {
            let p = scale.apply(c);
            if pts.last() != Some(&p) {
                pts.push(p);
                source.push(v);
            }
        }
        while pts.len() > 1 && pts.first() == pts.last() {
            pts.pop();
            source.pop();
        }
        if pts.len() < 3 {
            problem(
                ProblemKind::TooFewPoints,
                None,
                None,
                format!(
                    "ring has {} distinct points, at least 3 are needed",
                    pts.len()
                ),
            );
            continue;
        }
        match area_sign(&pts) {
            Ordering::Equal => problem(
                ProblemKind::SelfIntersection,
                None,
                None,
                "ring encloses no area".into(),
            ),
            Ordering::Less if rfc7946 && ring == 0 => problem(
                ProblemKind::ShellClockwise,
                None,
                None,
                "shell is clockwise; RFC 7946 wants counter-clockwise shells".into(),
            ),
            Ordering::Greater if rfc7946 && ring > 0 => problem(
                ProblemKind::HoleCounterClockwise,
                None,
                None,
                "hole is counter-clockwise; RFC 7946 wants clockwise holes".into(),
            ),
            _ => {}
        }
        let mut bbox = [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        for p in &pts {
            bbox = [
                bbox[0].min(p[0]),
                bbox[1].min(p[1]),
                bbox[2].max(p[0]),
                bbox[3].max(p[1]),
            ];
        }
        rings.push(Ring {
            pts,
            source,
            polygon,
            ring,
            bbox,
        });
    }
    Ok(Read { rings, scale })
}
