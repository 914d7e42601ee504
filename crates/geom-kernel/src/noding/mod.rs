//! Step 2, noding: the parametric split of crossing edges (where two edges must be cut:
//! [`crate::pair_predicates`]), with candidate pairs found chain against chain instead
//! of segment against segment, and everything the other boundary never comes near left
//! whole.
//!
//! A ring is cut into *monotone chains* ([`build`]): maximal runs of consecutive edges
//! that all go forward (or all backward) in sweep order `(x, y)`, and all up or all down
//! in y. Two edges of one chain never meet except consecutive ones at their common
//! vertex (their points are separated in sweep order), so only pairs of chains whose
//! boxes meet are compared, and inside such a pair recursive bisection (the box of a run
//! of edges is the box of its ends) narrows down to the edges that may meet ([`pairs`]):
//! the monotone-chain overlap search of GEOS's `MCIndexNoder` and JTS's `MonotoneChain`.
//! Each pass compares those edges ([`contacts`]) and cuts edges at their crossings and
//! at the hot pixels they pass through ([`snap`], [`hot_pixels`]); cut edges become
//! fragments and the passes repeat on them ([`cut`]), since a crossing rounded to the
//! grid can make a new contact; uncut runs stay chains, stored once, never copied or
//! re-sorted. Where the first pass cuts many edges, the second is a certificate from
//! the pairs of edges the first found near each other ([`near`], [`certificate`])
//! instead of a sweep. An edge that several rings run along (the border of neighbouring
//! cells) enters the chains once, as one segment with all their windings ([`shared`]):
//! the sweep would otherwise pair every copy with every other and with every edge near
//! it, to find what the merged segment's pieces give directly.
//!
//! The result is an [`Arrangement`] of *pieces*: the chains cut at every *node* (a point
//! where another boundary touches: a crossing, a shared vertex, a vertex on an edge), so
//! that pieces meet only at their ends. A circle crossing another twice is four pieces,
//! however many vertices it has, and the steps after this one (the classification
//! sweep, selection, assembly) work per piece: untouched chains are classified once and
//! linked once.

mod build;
mod certificate;
mod contacts;
mod cut;
mod hot_pixels;
mod hubs;
mod near;
mod pairs;
mod self_contact;
mod settled;
mod shared;
mod snap;
mod spikes;
#[cfg(test)]
mod tests;

use crate::arrangement::{Arrangement, Piece};
use crate::error::{GeomError, Result};
use crate::grid::Point;
use build::{build_chains, Chain};
use certificate::{agrees_with_full_pass, certify_cuts};
use contacts::{compare, Found, Marks, NoRecord, Pass};
use cut::{apply_cuts, pieces};
use hubs::Hubs;
use near::NearPairs;
use shared::SharedEdges;
use snap::{snap_from_near_pairs, snap_to_hot_pixels, snaps_as_the_search};
use spikes::Spikes;

/// How many passes of splitting may pass before the kernel reports a fault. A pass
/// after the first meets only the fragments of rounded crossings, which hot pixels keep
/// from walking: the passes end after one or two.
const MAX_PASSES: usize = 64;

/// One ring of the input to [`node_rings`]: its points (in the orientation it is to be
/// read in), the operand it belongs to, its tag, and whether to watch it for
/// self-contact.
pub(crate) struct RingInput<'a> {
    pub pts: &'a [Point],
    pub operand: usize,
    pub tag: u32,
    pub watch: bool,
}

/// A noded arrangement of pieces, and the watched rings found to meet themselves.
pub(crate) struct NodedPieces {
    pub arrangement: Arrangement,
    pub nonsimple_rings: Vec<u32>,
}

/// Nodes the rings: splits until no two edges cross or touch except at common
/// endpoints, then cuts the chains at every contact into pieces, merging coincident
/// pieces. With `track`, also reports the watched rings that meet themselves other than
/// at the common vertex of consecutive edges.
pub(crate) fn node_rings(rings: &[RingInput<'_>], track: bool) -> Result<NodedPieces> {
    node_rings_merging(rings, track, true)
}

/// [`node_rings`], merging identical edges of different rings before the sweep
/// ([`shared`]) only when `merge`: the same pieces either way.
pub(super) fn node_rings_merging(
    rings: &[RingInput<'_>],
    track: bool,
    merge: bool,
) -> Result<NodedPieces> {
    // Sized by the chains, once they are found (see [`build_chains`]).
    let mut pts: Vec<Point> = Vec::new();
    let mut chains: Vec<Chain> = Vec::new();
    let shared = if merge {
        SharedEdges::find(rings, track)
    } else {
        None
    };
    // The watched rings the first pass's merged segments run along.
    let tracked = build_chains(rings, shared.as_ref(), &mut pts, &mut chains);
    drop(shared);
    let spikes = Spikes::find(rings);
    let mut marks = Marks::default();
    let mut near = NearPairs {
        margin: 0,
        pairs: Vec::new(),
    };
    for pass in 0..MAX_PASSES {
        let mut found = Found::default();
        marks.nodes.grow(pts.len());
        // The first pass records its near pairs (for certifying its cuts without a second
        // pass, [`certificate`]) only when its first eighth (or first 64 chains) shows
        // many cuts: it is run again recording, at the cost of that prefix. A scene
        // without cuts (every pair sharing corners or edges) or with few (a second pass
        // over a few dirty fragments costs less than recording) runs the second pass in
        // full.
        // The pairs the sweep skips at hubs are not recorded as near pairs: with hubs the
        // first pass does not record, and a full second pass follows its cuts.
        let tracking = (track && pass == 0).then_some(&tracked);
        let hubs = Hubs::find(&pts, &chains, tracking);
        let stop_before = if pass == 0 && hubs.is_empty() {
            (chains.len() / 8).max(chains.len().min(64))
        } else {
            0
        };
        let mut this = Pass {
            pts: &pts,
            chains: &chains,
            all: pass == 0,
            track: tracking,
            stop_before,
            hubs: &hubs,
            spikes: &spikes,
        };
        let recorded = !compare(&this, &mut found, &mut marks, NoRecord);
        if recorded {
            found = Found::default();
            near.margin = near::margin(&pts);
            this.stop_before = 0;
            compare(&this, &mut found, &mut marks, &mut near);
        }
        // With the near pairs, the hot pixels are found from them (where that is cheap).
        let before = cfg!(debug_assertions).then(|| found.cuts.len());
        if recorded && snap_from_near_pairs(&pts, &chains, &near, &mut found) {
            if let Some(before) = before {
                debug_assert!(
                    snaps_as_the_search(&pts, &chains, &found, before),
                    "the near pairs missed a hot pixel"
                );
            }
        } else {
            snap_to_hot_pixels(&pts, &chains, &mut found);
        }
        // The crossings have cut their edges and found their hot pixels: freed before the
        // fragments are made.
        (found.hot, found.crossings) = (Vec::new(), Vec::new());
        if found.cuts.is_empty() {
            let pieces = pieces(&[&chains], &marks.nodes);
            drop(chains);
            return Ok(noded(pts, pieces, marks));
        }
        let mut cut_edges = Vec::new();
        let cut = apply_cuts(
            &mut pts,
            &chains,
            found.cuts,
            recorded.then_some(&mut cut_edges),
        );
        marks.nodes.grow(pts.len());
        if recorded {
            let before = cfg!(debug_assertions).then(|| marks.nodes.clone());
            if certify_cuts(&pts, &chains, &cut_edges, &near, &mut marks.nodes) {
                if let Some(before) = before {
                    let sorted = cut.clone().in_x0_order();
                    debug_assert!(
                        agrees_with_full_pass(&pts, &sorted, &before, &marks.nodes),
                        "the near pairs missed a contact"
                    );
                }
                // Only the pieces are left to make: the first pass's chains and records
                // are freed first, so the peak holds one set of chains.
                drop((cut_edges, chains, near));
                let pieces = pieces(&cut.parts(), &marks.nodes);
                drop(cut);
                return Ok(noded(pts, pieces, marks));
            }
        }
        cut.into_x0_order(&mut chains);
    }
    Err(GeomError::Internal(format!(
        "noding did not settle after {MAX_PASSES} passes"
    )))
}

/// The noded chains' pieces in sweep order, and the watched rings that met themselves
/// (each once).
fn noded(pts: Vec<Point>, pieces: Vec<Piece>, marks: Marks) -> NodedPieces {
    let Marks {
        nodes: _,
        mut nonsimple,
    } = marks;
    nonsimple.sort_unstable();
    nonsimple.dedup();
    NodedPieces {
        arrangement: Arrangement::sweep_order(pts, pieces),
        nonsimple_rings: nonsimple,
    }
}
