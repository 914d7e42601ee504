//! Integration tests of the public kernel API: exact areas on lattice inputs, fill rules,
//! union_all, degenerate and bad input, and area identities on seeded random stars.

use geom_kernel::{
    boolean, union_all, validate, BoolOp, ErrorKind, FillRule, GeomError, MultiPolygon, Operand,
    Options, Output, RingsView,
};

/// Owned flat buffers of one operand.
struct Rings {
    coords: Vec<[f64; 2]>,
    ring_offsets: Vec<i64>,
    polygon_offsets: Vec<i64>,
}

impl Rings {
    /// Polygons given as lists of rings.
    fn new(polygons: &[&[&[(f64, f64)]]]) -> Rings {
        let mut r = Rings {
            coords: vec![],
            ring_offsets: vec![0],
            polygon_offsets: vec![0],
        };
        for poly in polygons {
            for ring in *poly {
                r.coords.extend(ring.iter().map(|&(x, y)| [x, y]));
                r.ring_offsets.push(r.coords.len() as i64);
            }
            r.polygon_offsets.push(r.ring_offsets.len() as i64 - 1);
        }
        r
    }

    fn op(&self) -> Operand<'_> {
        Operand::new(RingsView {
            coords: &self.coords,
            ring_offsets: &self.ring_offsets,
            polygon_offsets: &self.polygon_offsets,
        })
    }
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<(f64, f64)> {
    vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
}

fn run(op: BoolOp, a: &Rings, b: &Rings) -> Output {
    boolean(op, &a.op(), &b.op(), &Options::default()).expect("valid input")
}

/// Valid by the kernel's own exact validator (OGC + RFC 7946), and checked here once more
/// in plain floating point: shells counter-clockwise, holes clockwise, no repeated vertex.
fn assert_well_formed(mp: &MultiPolygon) {
    let view = RingsView {
        coords: &mp.coords,
        ring_offsets: &mp.ring_offsets,
        polygon_offsets: &mp.polygon_offsets,
    };
    assert_eq!(validate(&view, true).unwrap(), vec![], "{mp:?}");
    for p in 0..mp.len() {
        for (k, ring) in mp.polygon(p).iter().enumerate() {
            assert!(ring.len() >= 3, "ring too short: {ring:?}");
            let n = ring.len();
            let twice: f64 = (0..n)
                .map(|i| {
                    let (a, b) = (ring[i], ring[(i + 1) % n]);
                    a[0] * b[1] - a[1] * b[0]
                })
                .sum();
            assert_eq!(twice > 0.0, k == 0, "winding of ring {k} of polygon {p}");
            let mut sorted: Vec<(u64, u64)> = ring
                .iter()
                .map(|c| (c[0].to_bits(), c[1].to_bits()))
                .collect();
            sorted.sort_unstable();
            assert!(
                sorted.windows(2).all(|w| w[0] != w[1]),
                "repeated vertex in {ring:?}"
            );
        }
    }
}

/// Each polygon as its shell's area and its holes' areas (unsigned, holes sorted), in
/// output order: what a structural assertion compares, since the summed area is the same
/// whichever shell a hole is listed under.
fn structure(mp: &MultiPolygon) -> Vec<(f64, Vec<f64>)> {
    let area = |ring: &[[f64; 2]]| {
        let n = ring.len();
        let twice: f64 = (0..n)
            .map(|i| ring[i][0] * ring[(i + 1) % n][1] - ring[(i + 1) % n][0] * ring[i][1])
            .sum();
        twice.abs() / 2.0
    };
    (0..mp.len())
        .map(|p| {
            let rings = mp.polygon(p);
            let mut holes: Vec<f64> = rings[1..].iter().map(|r| area(r)).collect();
            holes.sort_by(f64::total_cmp);
            (area(rings[0]), holes)
        })
        .collect()
}

#[test]
fn overlapping_rectangles_have_exact_areas() {
    let a = Rings::new(&[&[&rect(0.0, 0.0, 4.0, 3.0)]]);
    let b = Rings::new(&[&[&rect(2.0, 1.0, 6.0, 5.0)]]);
    for (op, area) in [
        (BoolOp::Union, 24.0),
        (BoolOp::Intersection, 4.0),
        (BoolOp::Difference, 8.0),
        (BoolOp::Xor, 20.0),
    ] {
        let out = run(op, &a, &b);
        assert_eq!(out.polygons.area(), area, "{op:?}");
        assert_well_formed(&out.polygons);
    }
}

#[test]
fn shared_edges_same_and_opposite_direction() {
    // B shares A's right edge, running the other way (both counter-clockwise).
    let a = Rings::new(&[&[&rect(0.0, 0.0, 2.0, 2.0)]]);
    let b = Rings::new(&[&[&rect(2.0, 0.0, 4.0, 2.0)]]);
    let union = run(BoolOp::Union, &a, &b);
    assert_eq!(union.polygons.len(), 1);
    assert_eq!(
        union.polygons.polygon(0)[0].len(),
        4,
        "the shared edge is gone"
    );
    assert!(run(BoolOp::Intersection, &a, &b).polygons.is_empty());
    assert_eq!(run(BoolOp::Difference, &a, &b).polygons.area(), 4.0);
    // Identical operands share every edge in the same direction.
    assert_eq!(run(BoolOp::Intersection, &a, &a).polygons.area(), 4.0);
    assert!(run(BoolOp::Xor, &a, &a).polygons.is_empty());
    assert!(run(BoolOp::Difference, &a, &a).polygons.is_empty());
}

#[test]
fn holes_any_winding_and_islands() {
    // Shell given clockwise, hole counter-clockwise: orientation fixing repairs both.
    let mut shell = rect(0.0, 0.0, 10.0, 10.0);
    shell.reverse();
    let mut hole = rect(2.0, 2.0, 8.0, 8.0);
    hole.reverse();
    hole.reverse();
    let island = rect(4.0, 4.0, 6.0, 6.0);
    let a = Rings::new(&[&[&shell, &hole], &[&island]]);
    let empty = Rings::new(&[]);
    let out = run(BoolOp::Union, &a, &empty);
    assert_eq!(out.polygons.area(), 100.0 - 36.0 + 4.0);
    assert_eq!(
        structure(&out.polygons),
        [(100.0, vec![36.0]), (4.0, vec![])]
    );
    assert_well_formed(&out.polygons);
    // Punch through the ring and the island: four parts, no holes left.
    let b = Rings::new(&[&[&rect(-1.0, 4.5, 11.0, 5.5)]]);
    let cut = run(BoolOp::Difference, &a, &b);
    assert_eq!(cut.polygons.area(), 68.0 - 2.0 * 2.0 - 2.0 * 1.0);
    let mut parts = structure(&cut.polygons);
    parts.sort_by(|x, y| x.0.total_cmp(&y.0));
    assert_eq!(
        parts,
        [(1.0, vec![]), (1.0, vec![]), (30.0, vec![]), (30.0, vec![])]
    );
    assert_well_formed(&cut.polygons);
}

#[test]
fn overlapping_parts_union_and_overlapping_holes_stay_holes() {
    let a = Rings::new(&[&[&rect(0.0, 0.0, 4.0, 4.0)], &[&rect(2.0, 0.0, 6.0, 4.0)]]);
    assert_eq!(
        run(BoolOp::Union, &a, &Rings::new(&[])).polygons.area(),
        24.0
    );
    let holes = Rings::new(&[&[
        &rect(0.0, 0.0, 10.0, 10.0),
        &rect(1.0, 1.0, 5.0, 5.0),
        &rect(3.0, 3.0, 7.0, 7.0),
    ]]);
    let out = run(BoolOp::Union, &holes, &Rings::new(&[]));
    assert_eq!(out.polygons.area(), 100.0 - 28.0);
    // The two holes merge into one hole of eight vertices.
    assert_eq!(structure(&out.polygons), [(100.0, vec![28.0])]);
    assert_eq!(out.polygons.polygon(0)[1].len(), 8);
    assert_well_formed(&out.polygons);
}

#[test]
fn self_crossing_ring_is_filled_by_its_own_non_zero_winding() {
    // A bowtie: two lobes of opposite orientation, each of area 1.
    let bowtie = Rings::new(&[&[&[(0.0, 0.0), (2.0, 2.0), (2.0, 0.0), (0.0, 2.0)]]]);
    let empty = Rings::new(&[]);
    let structure = run(BoolOp::Union, &bowtie, &empty);
    assert_eq!(structure.polygons.area(), 2.0);
    assert_eq!(structure.polygons.len(), 2);
    let fill = |f| {
        boolean(
            BoolOp::Union,
            &bowtie.op().with_fill(Some(f)),
            &empty.op(),
            &Options::default(),
        )
        .unwrap()
        .polygons
        .area()
    };
    assert_eq!(fill(FillRule::EvenOdd), 2.0);
    assert_eq!(fill(FillRule::NonZero), 2.0);
    assert_eq!(fill(FillRule::Positive), 1.0);
    assert_eq!(fill(FillRule::Negative), 1.0);
}

#[test]
fn fill_rules_on_nested_rings() {
    // Two counter-clockwise squares, one inside the other: winding 2 in the middle.
    let nested = Rings::new(&[&[&rect(0.0, 0.0, 4.0, 4.0)], &[&rect(1.0, 1.0, 3.0, 3.0)]]);
    let empty = Rings::new(&[]);
    let area = |f| {
        boolean(
            BoolOp::Union,
            &nested.op().with_fill(f),
            &empty.op(),
            &Options::default(),
        )
        .unwrap()
        .polygons
        .area()
    };
    assert_eq!(area(Some(FillRule::EvenOdd)), 12.0);
    assert_eq!(area(Some(FillRule::NonZero)), 16.0);
    assert_eq!(area(Some(FillRule::Positive)), 16.0);
    assert_eq!(area(Some(FillRule::Negative)), 0.0);
    assert_eq!(area(None), 16.0);
}

#[test]
fn union_all_of_a_row_of_touching_squares() {
    let squares: Vec<Rings> = (0..17)
        .map(|i| Rings::new(&[&[&rect(i as f64, 0.0, i as f64 + 1.0, 1.0)]]))
        .collect();
    let ops: Vec<Operand<'_>> = squares.iter().map(Rings::op).collect();
    let out = union_all(&ops, &Options::default()).unwrap();
    assert_eq!(out.polygons.len(), 1);
    assert_eq!(out.polygons.polygon(0)[0].len(), 4);
    assert_eq!(out.polygons.area(), 17.0);
    assert!(union_all(&[], &Options::default())
        .unwrap()
        .polygons
        .is_empty());
}

#[test]
fn degenerate_rings_are_reported_not_used() {
    let a = Rings::new(&[
        &[&rect(0.0, 0.0, 1.0, 1.0)],
        &[&[(5.0, 5.0), (6.0, 6.0), (5.0, 5.0)]],
        &[&[(7.0, 7.0), (7.0, 7.0)]],
    ]);
    let out = run(BoolOp::Union, &a, &Rings::new(&[]));
    assert_eq!(out.polygons.area(), 1.0);
    let polys: Vec<_> = out.degenerate.iter().map(|l| l.polygon).collect();
    assert_eq!(polys, vec![Some(1), Some(2)]);
}

#[test]
fn bad_input_is_an_error_with_its_location() {
    let a = Rings::new(&[
        &[&rect(0.0, 0.0, 1.0, 1.0)],
        &[&[(0.0, 0.0), (f64::NAN, 1.0), (1.0, 1.0)]],
    ]);
    let err = boolean(BoolOp::Union, &a.op(), &a.op(), &Options::default()).unwrap_err();
    match err {
        GeomError::InvalidInput {
            kind,
            location,
            reason,
        } => {
            assert_eq!(kind, ErrorKind::NonFinite);
            assert_eq!(
                (location.polygon, location.ring, location.vertex),
                (Some(1), Some(0), Some(1))
            );
            assert!(reason.contains("non-finite"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    let big = Rings::new(&[&[&rect(0.0, 0.0, 1e10, 1.0)]]);
    let opts = Options {
        grid_size: Some(1e-9),
    };
    let err = boolean(BoolOp::Union, &big.op(), &big.op(), &opts).unwrap_err();
    assert!(err.to_string().contains("too large for the grid"), "{err}");
    assert!(
        matches!(
            err,
            GeomError::InvalidInput {
                kind: ErrorKind::TooLarge,
                ..
            }
        ),
        "{err:?}"
    );
    let bad_offsets = RingsView {
        coords: &[[0.0, 0.0]],
        ring_offsets: &[0, 5],
        polygon_offsets: &[0, 1],
    };
    assert!(matches!(
        boolean(
            BoolOp::Union,
            &Operand::new(bad_offsets),
            &a.op(),
            &Options::default()
        ),
        Err(GeomError::InvalidInput {
            kind: ErrorKind::Layout,
            ..
        })
    ));
}

#[test]
fn grid_size_snaps_the_answer() {
    let a = Rings::new(&[&[&rect(0.04, 0.0, 1.01, 1.0)]]);
    let b = Rings::new(&[&[&rect(0.5, 0.5, 2.0, 2.0)]]);
    let out = boolean(
        BoolOp::Union,
        &a.op(),
        &b.op(),
        &Options {
            grid_size: Some(0.5),
        },
    )
    .unwrap();
    assert_eq!(out.grid_unit, 0.5);
    assert!(out
        .polygons
        .coords
        .iter()
        .flatten()
        .all(|v| (v * 2.0).fract() == 0.0));
    assert_eq!(out.polygons.area(), 1.0 + 2.25 - 0.25);
}

/// A deterministic generator (SplitMix64), so the crate needs no dependency for tests.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    fn star(&mut self, n: usize, cx: f64, cy: f64) -> Vec<(f64, f64)> {
        let mut angles: Vec<f64> = (0..n)
            .map(|_| self.next() * std::f64::consts::TAU)
            .collect();
        angles.sort_by(f64::total_cmp);
        angles
            .into_iter()
            .map(|t| {
                let r = 0.2 + 0.8 * self.next();
                (cx + r * t.cos(), cy + r * t.sin())
            })
            .collect()
    }
}

#[test]
fn area_identities_on_random_stars() {
    let mut rng = Rng(7);
    for case in 0..300 {
        let a = rng.star(3 + case % 17, 0.0, 0.0);
        let (cx, cy) = (rng.next() - 0.5, rng.next() - 0.5);
        let b = rng.star(3 + case % 11, cx, cy);
        let (a, b) = (Rings::new(&[&[&a]]), Rings::new(&[&[&b]]));
        let area = |op| {
            let out = run(op, &a, &b);
            assert_well_formed(&out.polygons);
            out.polygons.area()
        };
        let empty = Rings::new(&[]);
        let (aa, bb) = (
            run(BoolOp::Union, &a, &empty).polygons.area(),
            run(BoolOp::Union, &b, &empty).polygons.area(),
        );
        let (u, i, d, x) = (
            area(BoolOp::Union),
            area(BoolOp::Intersection),
            area(BoolOp::Difference),
            area(BoolOp::Xor),
        );
        let tol = 1e-12;
        assert!(
            (u + i - aa - bb).abs() < tol,
            "case {case}: |A∪B| + |A∩B| = |A| + |B|"
        );
        assert!((x - (u - i)).abs() < tol, "case {case}: xor");
        assert!((d - (aa - i)).abs() < tol, "case {case}: difference");
    }
}

#[test]
fn a_hole_outside_its_shell_removes_nothing_from_other_parts() {
    // Found by tests/test_exact.py (stray_holes): polygon 1's hole lies in polygon 0.
    let square = rect(0.0, 0.0, 10.0, 10.0);
    let small = rect(20.0, 0.0, 21.0, 1.0);
    let stray = rect(4.0, 4.0, 6.0, 6.0);
    let a = Rings::new(&[&[&square], &[&small, &stray]]);
    let out = run(BoolOp::Union, &a, &Rings::new(&[]));
    assert_eq!(out.polygons.area(), 101.0);
    assert_eq!(structure(&out.polygons), [(100.0, vec![]), (1.0, vec![])]);
    assert_well_formed(&out.polygons);
    // A hole nested in another hole of its polygon, under another part, likewise.
    let lake = rect(1.0, 1.0, 9.0, 9.0);
    let inner = rect(3.0, 3.0, 5.0, 5.0);
    let island = rect(2.0, 2.0, 6.0, 6.0);
    let b = Rings::new(&[&[&square, &lake, &inner], &[&island]]);
    let out = run(BoolOp::Union, &b, &Rings::new(&[]));
    assert_eq!(out.polygons.area(), 100.0 - 64.0 + 16.0);
    assert_eq!(
        structure(&out.polygons),
        [(100.0, vec![64.0]), (16.0, vec![])]
    );
    assert_well_formed(&out.polygons);
}

#[test]
fn holes_around_an_island_go_to_the_outer_shell() {
    // Issue 15: three holes of A and the triangle B touch at the diamond's corners; the
    // difference and the xor have the square (1,1)-(3,3) as a hole of the outer square
    // and the diamond as a polygon of its own, touching that hole at four points.
    let a = Rings::new(&[&[
        &rect(0.0, 0.0, 4.0, 4.0),
        &[(1.0, 1.0), (1.0, 2.0), (2.0, 1.0)],
        &[(1.0, 2.0), (1.0, 3.0), (2.0, 3.0)],
        &[(2.0, 3.0), (3.0, 3.0), (3.0, 2.0)],
    ]]);
    let b = Rings::new(&[&[&[(2.0, 1.0), (3.0, 1.0), (3.0, 2.0)]]]);
    for op in [BoolOp::Difference, BoolOp::Xor] {
        let out = run(op, &a, &b);
        assert_eq!(
            structure(&out.polygons),
            [(16.0, vec![4.0]), (2.0, vec![])],
            "{op:?}"
        );
        assert_well_formed(&out.polygons);
    }
}

#[test]
fn collinear_rings_are_degenerate_too() {
    let a = Rings::new(&[
        &[&rect(0.0, 0.0, 1.0, 1.0)],
        &[&[(0.0, 5.0), (1.0, 5.0), (3.0, 5.0), (2.0, 5.0)]],
    ]);
    let out = run(BoolOp::Union, &a, &Rings::new(&[]));
    assert_eq!(out.polygons.area(), 1.0);
    assert_eq!(out.degenerate.len(), 1);
    assert_eq!(out.degenerate[0].polygon, Some(1));
}

#[test]
fn holes_of_a_degenerate_shell_subtract_nothing() {
    // Found by tests/test_fuzz.py: polygon 1 is an empty shell with a hole over polygon 0.
    let tri = vec![(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)];
    let a = Rings::new(&[&[&tri], &[&[(5.0, 5.0), (5.0, 5.0)], &tri]]);
    let out = run(BoolOp::Union, &a, &Rings::new(&[]));
    assert_eq!(out.polygons.area(), 0.5);
}

/// A simple ring whose shoelace partial sums run far beyond its area: a spiral band of
/// 400 turns at the grid's full extent (unit 2^-59 for coordinates up to 1, so a turn adds
/// about 2^120 to the doubled area relative to the first vertex, and the partial sums
/// reach about 2^128 before the way back cancels them). With 2^60 grid coordinates they
/// overflowed the `i128` blocks of 2^16 terms the area was summed in: a panic under
/// overflow checks, and without them a wrong area (and orientation) whenever a block
/// ended while its sum was out of range.
#[test]
fn spiral_of_many_turns_keeps_its_orientation() {
    let (turns, per_turn) = (400usize, 8usize);
    let steps = turns * per_turn;
    let pitch = 0.5 / turns as f64;
    let point = |k: usize, inset: f64| {
        let t = k as f64 / per_turn as f64;
        let r = 1.0 - pitch * t - inset;
        let angle = std::f64::consts::TAU * t;
        (r * angle.cos(), r * angle.sin())
    };
    let mut ring: Vec<(f64, f64)> = (0..=steps).map(|k| point(k, 0.0)).collect();
    ring.extend((0..=steps).rev().map(|k| point(k, 0.4 * pitch)));
    let twice: f64 = (0..ring.len())
        .map(|i| {
            let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
            a.0 * b.1 - a.1 * b.0
        })
        .sum();
    let area = twice / 2.0;
    assert!(area > 0.5, "{area}");
    for reversed in [false, true] {
        let mut r = ring.clone();
        if reversed {
            r.reverse();
        }
        let spiral = Rings::new(&[&[&r]]);
        let out = run(BoolOp::Union, &spiral, &Rings::new(&[]));
        let got = out.polygons.area();
        assert!((got - area).abs() < 1e-9 * area, "{got} vs {area}");
        assert_eq!(out.polygons.len(), 1);
    }
}

/// The intersection focus (a unit square inside a triangle reaching 1e300) clips by the
/// offsets: bad offsets are an input error there too, not a panic.
#[test]
fn focused_intersection_checks_the_offsets_first() {
    let triangle = [[0.0, 0.0], [1e300, 0.0], [0.0, 1e300]];
    let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    let a = Operand::new(RingsView {
        coords: &triangle,
        ring_offsets: &[0, 3],
        polygon_offsets: &[0, 1],
    });
    let good = Operand::new(RingsView {
        coords: &square,
        ring_offsets: &[0, 4],
        polygon_offsets: &[0, 1],
    });
    let out = boolean(BoolOp::Intersection, &a, &good, &Options::default()).unwrap();
    assert_eq!(out.polygons.area(), 1.0);
    let bad = Operand::new(RingsView {
        coords: &square,
        ring_offsets: &[0, 9],
        polygon_offsets: &[0, 1],
    });
    let err = boolean(BoolOp::Intersection, &a, &bad, &Options::default()).unwrap_err();
    assert!(matches!(err, GeomError::InvalidInput { .. }), "{err:?}");
}
