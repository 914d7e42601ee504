//! Regression cases found by the fuzzer (`fuzz/fuzz_targets/boolean.rs`), named after
//! what broke, decoded from the crash inputs (the target reads coordinates as small
//! integers times a scale). Each must give a valid answer. The crash inputs themselves
//! are kept among the fuzzer's seeds (`fuzz/seeds/boolean/`).

use geom_kernel::{boolean, validate, BoolOp, FillRule, Operand, Options, RingsView};

fn assert_valid_for_every_op(
    a: RingsView<'_>,
    fa: Option<FillRule>,
    b: RingsView<'_>,
    fb: Option<FillRule>,
) {
    for op in [
        BoolOp::Union,
        BoolOp::Intersection,
        BoolOp::Difference,
        BoolOp::Xor,
    ] {
        let out = boolean(
            op,
            &Operand::new(a).with_fill(fa),
            &Operand::new(b).with_fill(fb),
            &Options::default(),
        )
        .unwrap_or_else(|e| panic!("{op:?}: {e}"));
        let mp = &out.polygons;
        let view = RingsView {
            coords: &mp.coords,
            ring_offsets: &mp.ring_offsets,
            polygon_offsets: &mp.polygon_offsets,
        };
        assert_eq!(validate(&view, true).unwrap(), vec![], "{op:?}");
    }
}

/// Two nearly coincident edges crossing a horizontal one: without hot pixels, each pass
/// of the split rounded a new crossing one grid unit further along, and noding never
/// settled (fuzz crash-1eb03c86).
#[test]
fn nearly_parallel_crossings_walking_along_an_edge() {
    let a = [
        [1.1e-08, 1.2e-08],
        [9e-09, 1.1e-08],
        [1.2e-08, 1.1e-08],
        [0.0, 8e-09],
        [0.0, 4e-09],
    ];
    let b = [
        [1.1e-08, 1.2e-08],
        [9e-09, 1.1e-08],
        [1.2e-08, 1.1e-08],
        [0.0, 8e-09],
        [8e-09, 0.0],
    ];
    assert_walking_case_valid(&a, &b);
}

/// The operands of crash-1eb03c86 (five points each) as its input has them: `a` one
/// ring, `b` one ring and a second polygon of one empty ring; `b` under the negative
/// fill rule.
fn assert_walking_case_valid(a: &[[f64; 2]], b: &[[f64; 2]]) {
    let va = RingsView {
        coords: a,
        ring_offsets: &[0, 5],
        polygon_offsets: &[0, 1],
    };
    let vb = RingsView {
        coords: b,
        ring_offsets: &[0, 5, 5],
        polygon_offsets: &[0, 1, 2],
    };
    assert_valid_for_every_op(va, None, vb, Some(FillRule::Negative));
}

/// A ring touching another ring inside an edge is valid (OGC allows rings to touch at
/// points); the validator once called it a crossing (fuzz crash-67340f3f: one
/// self-crossing ring against nothing, union; these are the fuzz input's coordinates
/// exactly, as the target decodes its bytes).
#[test]
fn touch_inside_an_edge_after_collinear_vertex_removal() {
    let b: Vec<[f64; 2]> = [(0, 1), (1, 5), (0, 0), (1, 15), (3, 5), (0, 5)]
        .iter()
        .map(|&(x, y)| [x as f64 * 1e-9, y as f64 * 1e-9])
        .collect();
    let vb = RingsView {
        coords: &b,
        ring_offsets: &[0, 6],
        polygon_offsets: &[0, 1],
    };
    assert_valid_for_every_op(RingsView::EMPTY, None, vb, None);
}

/// A nearly collinear spike shell (exactly collinear at integer scale, not after
/// snapping 1e-9 multiples), a hole and a self-crossing part: the self-crossing part was
/// resolved alone and came back with repeated vertices (fuzz crash-0a3533c0).
#[test]
fn snapped_spike_shell_with_hole_and_self_crossing_part() {
    let b: Vec<[f64; 2]> = [
        (12, 12),
        (4, 4),
        (11, 11),
        (11, 11),
        (11, 11),
        (11, 11),
        (11, 15),
        (5, 4),
        (4, 4),
        (4, 14),
        (11, 11),
        (0, 15),
    ]
    .iter()
    .map(|&(x, y)| [x as f64 * 1e-9, y as f64 * 1e-9])
    .collect();
    let vb = RingsView {
        coords: &b,
        ring_offsets: &[0, 3, 9, 12],
        polygon_offsets: &[0, 2, 3],
    };
    assert_valid_for_every_op(vb, None, RingsView::EMPTY, None);
}

/// The fuzz input of crash-1eb03c86 itself: the coordinates as the fuzz target makes
/// them (small integers times `1e-9`, so `11e-9` is `1.1000000000000001e-08`, not the
/// literal `1.1e-08` of the reduced case above, and lands on other grid points).
#[test]
fn nearly_parallel_crossings_walking_along_an_edge_as_fuzzed() {
    let scaled = |v: &[(i32, i32)]| -> Vec<[f64; 2]> {
        v.iter()
            .map(|&(x, y)| [x as f64 * 1e-9, y as f64 * 1e-9])
            .collect()
    };
    let a = scaled(&[(11, 12), (9, 11), (12, 11), (0, 8), (0, 4)]);
    let b = scaled(&[(11, 12), (9, 11), (12, 11), (0, 8), (8, 0)]);
    assert_walking_case_valid(&a, &b);
}
