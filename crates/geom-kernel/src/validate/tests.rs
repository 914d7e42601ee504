//! One test per rule, on the shapes of issue 15 and small edge cases.

use super::*;
use ProblemKind::*;

/// Problems of `polygons`, each a list of rings (shell first).
fn check_with(polygons: &[&[&[[f64; 2]]]], options: &ValidateOptions) -> Report {
    let (mut coords, mut rings, mut polys) = (Vec::new(), vec![0i64], vec![0i64]);
    for polygon in polygons {
        for ring in *polygon {
            coords.extend_from_slice(ring);
            rings.push(coords.len() as i64);
        }
        polys.push(rings.len() as i64 - 1);
    }
    let view = RingsView {
        coords: &coords,
        ring_offsets: &rings,
        polygon_offsets: &polys,
    };
    validate_with(&view, options).unwrap()
}

fn kinds(polygons: &[&[&[[f64; 2]]]]) -> Vec<ProblemKind> {
    let options = ValidateOptions {
        rfc7946: false,
        ..ValidateOptions::default()
    };
    check_with(polygons, &options)
        .problems
        .iter()
        .map(|p| p.kind)
        .collect()
}

fn square(x0: f64, y0: f64, side: f64) -> Vec<[f64; 2]> {
    vec![
        [x0, y0],
        [x0 + side, y0],
        [x0 + side, y0 + side],
        [x0, y0 + side],
    ]
}

fn reversed(ring: &[[f64; 2]]) -> Vec<[f64; 2]> {
    ring.iter().rev().copied().collect()
}

#[test]
fn valid_polygon_with_hole_and_rfc7946_winding() {
    let (shell, hole) = (square(0.0, 0.0, 4.0), reversed(&square(1.0, 1.0, 1.0)));
    assert_eq!(kinds(&[&[&shell, &hole]]), vec![]);
    let strict = ValidateOptions {
        rfc7946: true,
        ..ValidateOptions::default()
    };
    assert_eq!(check_with(&[&[&shell, &hole]], &strict).problems, vec![]);
    let cw = reversed(&shell);
    let found = check_with(&[&[&cw, &shell[..]]], &strict).problems;
    let found: Vec<_> = found.iter().map(|p| p.kind).collect();
    assert!(found.contains(&ShellClockwise) && found.contains(&HoleCounterClockwise));
}

#[test]
fn too_few_points_non_finite_and_not_closed() {
    assert_eq!(
        kinds(&[&[&[[0.0, 0.0], [1.0, 1.0], [0.0, 0.0]]]]),
        vec![TooFewPoints]
    );
    assert_eq!(
        kinds(&[&[&[[0.0, 0.0], [f64::NAN, 1.0], [1.0, 0.0]]]]),
        vec![NonFinite]
    );
    let open = square(0.0, 0.0, 1.0);
    let closed = ValidateOptions {
        closed: true,
        ..ValidateOptions::default()
    };
    let found = check_with(&[&[&open]], &closed).problems;
    assert_eq!(
        found.iter().map(|p| p.kind).collect::<Vec<_>>(),
        vec![NotClosed]
    );
    assert_eq!(kinds(&[&[&open]]), vec![], "open rings are read as closed");
}

#[test]
fn self_crossing_folding_and_touching_rings() {
    let bowtie = [[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 2.0]];
    assert!(kinds(&[&[&bowtie]]).contains(&SelfIntersection));
    let spike = [[0.0, 0.0], [2.0, 0.0], [3.0, 0.0], [2.0, 0.0], [2.0, 2.0]];
    // folds back at (3, 0), and so touches itself at (2, 0)
    assert_eq!(kinds(&[&[&spike]]), vec![SelfTouch, SelfIntersection]);
    // a vertex repeated: the ring touches itself
    let pinched = [
        [0.0, 0.0],
        [2.0, 0.0],
        [1.0, 1.0],
        [2.0, 2.0],
        [0.0, 2.0],
        [1.0, 1.0],
    ];
    let found = check_with(&[&[&pinched]], &ValidateOptions::default()).problems;
    assert_eq!(found.len(), 1);
    assert_eq!((found[0].kind, found[0].vertex), (SelfTouch, Some(5)));
    // a vertex on its own edge
    let on_edge = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [2.0, 0.0], [0.0, 4.0]];
    assert_eq!(kinds(&[&[&on_edge]]), vec![SelfTouch]);
}

#[test]
fn rings_may_touch_at_a_vertex_or_inside_an_edge() {
    let shell = square(0.0, 0.0, 4.0);
    let at_vertex = [[0.0, 0.0], [1.0, 2.0], [2.0, 1.0]];
    assert_eq!(kinds(&[&[&shell, &at_vertex]]), vec![]);
    let inside_edge = [[2.0, 0.0], [1.0, 1.0], [3.0, 1.0]];
    assert_eq!(kinds(&[&[&shell, &inside_edge]]), vec![]);
    // two holes touching at one point
    let a = [[1.0, 1.0], [2.0, 2.0], [1.0, 2.0]];
    let b = [[2.0, 2.0], [3.0, 3.0], [3.0, 2.0]];
    assert_eq!(kinds(&[&[&shell, &a, &b]]), vec![]);
}

#[test]
fn a_hole_crossing_its_shell_at_a_vertex_crosses() {
    // the hole's vertex is the shell's vertex (4, 4) and its edges leave on both sides
    let shell = square(0.0, 0.0, 4.0);
    let hole = [[4.0, 4.0], [2.0, 3.0], [5.0, 2.0]];
    assert!(kinds(&[&[&shell, &hole]]).contains(&RingsIntersect));
}

#[test]
fn diamond_hole_disconnects_the_interior() {
    let shell = square(0.0, 0.0, 10.0);
    let diamond = [[0.0, 5.0], [5.0, 0.0], [10.0, 5.0], [5.0, 10.0]];
    assert_eq!(kinds(&[&[&shell, &diamond]]), vec![DisconnectedInterior]);
}

#[test]
fn chain_of_holes_cutting_the_interior() {
    // three holes touching in a chain from the bottom side to the top side
    let shell = square(0.0, 0.0, 3.0);
    let h1 = [[1.0, 0.0], [2.0, 1.0], [1.0, 1.0]];
    let h2 = [[2.0, 1.0], [2.0, 2.0], [1.0, 2.0]];
    let h3 = [[1.0, 2.0], [1.5, 2.5], [1.0, 3.0]];
    assert_eq!(
        kinds(&[&[&shell, &h1, &h2, &h3]]),
        vec![DisconnectedInterior]
    );
    // the same chain without its last link is fine
    assert_eq!(kinds(&[&[&shell, &h1, &h2]]), vec![]);
}

#[test]
fn issue_example_hole_under_the_wrong_shell() {
    // issue 15, part 1: the outer square without a hole, and the diamond whose "hole" is
    // the square (1,1)-(3,3): that hole lies outside the diamond.
    let outer = square(0.0, 0.0, 4.0);
    let diamond = [[1.0, 2.0], [2.0, 1.0], [3.0, 2.0], [2.0, 3.0]];
    let hole = reversed(&square(1.0, 1.0, 2.0));
    let found = kinds(&[&[&outer], &[&diamond, &hole]]);
    assert!(found.contains(&HoleOutsideShell), "{found:?}");
}

#[test]
fn nested_holes() {
    // S1 with hole H1, an island S2 inside H1 with hole H2, and H2 listed under S1
    let s1 = square(0.0, 0.0, 10.0);
    let h1 = square(1.0, 1.0, 8.0);
    let s2 = square(2.0, 2.0, 6.0);
    let h2 = square(3.0, 3.0, 4.0);
    assert_eq!(kinds(&[&[&s1, &h1], &[&s2, &h2]]), vec![]);
    assert_eq!(kinds(&[&[&s1, &h1, &h2], &[&s2]]), vec![NestedHoles]);
}

#[test]
fn nested_shells_and_islands_in_holes() {
    let (outer, inner) = (square(0.0, 0.0, 10.0), square(2.0, 2.0, 2.0));
    assert_eq!(kinds(&[&[&outer], &[&inner]]), vec![NestedShells]);
    let hole = square(1.0, 1.0, 5.0);
    assert_eq!(kinds(&[&[&outer, &hole], &[&inner]]), vec![]);
    // touching the hole from inside at a vertex is still fine
    let touching = [[1.0, 1.0], [3.0, 2.0], [2.0, 3.0]];
    assert_eq!(kinds(&[&[&outer, &hole], &[&touching]]), vec![]);
}

#[test]
fn polygons_overlap_share_edges_or_touch_at_points() {
    let a = square(0.0, 0.0, 2.0);
    assert!(kinds(&[&[&a], &[&square(1.0, 1.0, 2.0)]]).contains(&Overlap));
    assert_eq!(kinds(&[&[&a], &[&square(2.0, 0.0, 2.0)]]), vec![SharedEdge]);
    assert_eq!(
        kinds(&[&[&a], &[&square(2.0, 2.0, 2.0)]]),
        vec![],
        "a corner"
    );
    // one polygon's vertex on the other's edge
    let tri = [[2.0, 1.0], [3.0, 0.0], [3.0, 2.0]];
    assert_eq!(kinds(&[&[&a], &[&tri]]), vec![]);
    // meeting only at two corners of `a`, passing through it at both
    let through = [[0.0, 0.0], [1.5, 0.5], [2.0, 2.0], [-1.0, 3.0]];
    let found = kinds(&[&[&a], &[&through]]);
    assert!(found.contains(&Overlap), "{found:?}");
}

#[test]
fn every_problem_is_reported_and_limits_say_how_many_more() {
    for n in [5usize, 15, 30, 60] {
        let squares: Vec<Vec<[f64; 2]>> = (0..n).map(|i| square(i as f64, 0.0, 1.0)).collect();
        let polygons: Vec<Vec<&[[f64; 2]]>> = squares.iter().map(|s| vec![&s[..]]).collect();
        let polygons: Vec<&[&[[f64; 2]]]> = polygons.iter().map(|p| &p[..]).collect();
        let all = check_with(&polygons, &ValidateOptions::default());
        assert_eq!(all.problems.len(), n - 1);
        assert!(all.problems.iter().all(|p| p.kind == SharedEdge));
        let limited = ValidateOptions {
            max_problems: Some(3),
            ..ValidateOptions::default()
        };
        let some = check_with(&polygons, &limited);
        assert_eq!((some.problems.len(), some.more), (3, n - 4));
        assert_eq!(some.problems[..], all.problems[..3]);
    }
}

#[test]
fn exact_where_a_grid_would_round() {
    // 0.1 beside 1e6: the vertex is exactly on the other polygon's edge (a valid touch),
    // or one ulp inside it (an overlap); a grid fitted to 1e6 cannot tell them apart.
    let big = [[0.0, 0.0], [1e6, 0.0], [1e6, 1e6]];
    let touch = [[0.1, 0.1], [0.1, 1.0], [-1.0, 1.0]];
    assert_eq!(kinds(&[&[&big], &[&touch]]), vec![]);
    let inside = f64::from_bits(0.1f64.to_bits() - 1);
    let poke = [[0.1, inside], [0.1, 1.0], [-1.0, 1.0]];
    assert!(kinds(&[&[&big], &[&poke]]).contains(&Overlap));
}

#[test]
fn tiny_and_huge_coordinates() {
    let s = 1e-300;
    let small: Vec<[f64; 2]> = square(0.0, 0.0, 4.0)
        .iter()
        .map(|&[x, y]| [x * s, y * s])
        .collect();
    let bowtie: Vec<[f64; 2]> = [[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 2.0]]
        .iter()
        .map(|&[x, y]| [x * s, y * s])
        .collect();
    assert_eq!(kinds(&[&[&small]]), vec![]);
    assert!(kinds(&[&[&bowtie]]).contains(&SelfIntersection));
    let view = RingsView {
        coords: &[[1e-300, 0.0], [1e300, 0.0], [0.0, 1e300]],
        ring_offsets: &[0, 3],
        polygon_offsets: &[0, 1],
    };
    assert!(
        validate(&view, false).is_err(),
        "a span over 2^930 is refused"
    );
}

#[test]
fn many_holes_and_islands_through_the_bucketed_locator() {
    // a 64-gon shell (indexed: more than 32 edges, more than 4 holes) with a row of
    // holes, each with an island; then one hole moved outside and one island unholed
    let shell: Vec<[f64; 2]> = (0..64)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 64.0;
            [50.0 + 60.0 * a.cos(), 50.0 + 60.0 * a.sin()]
        })
        .collect();
    let holes: Vec<Vec<[f64; 2]>> = (0..8)
        .map(|k| square(10.0 * k as f64 + 10.0, 40.0, 8.0))
        .collect();
    let islands: Vec<Vec<[f64; 2]>> = (0..8)
        .map(|k| square(10.0 * k as f64 + 12.0, 42.0, 4.0))
        .collect();
    let mut rings: Vec<&[[f64; 2]]> = vec![&shell];
    rings.extend(holes.iter().map(|h| &h[..]));
    let mut polygons: Vec<Vec<&[[f64; 2]]>> = vec![rings.clone()];
    polygons.extend(islands.iter().map(|i| vec![&i[..]]));
    let view: Vec<&[&[[f64; 2]]]> = polygons.iter().map(|p| &p[..]).collect();
    assert_eq!(kinds(&view), vec![]);
    let outside = square(200.0, 40.0, 8.0);
    rings[3] = &outside;
    let mut moved = polygons.clone();
    moved[0] = rings.clone();
    let view: Vec<&[&[[f64; 2]]]> = moved.iter().map(|p| &p[..]).collect();
    // hole 3 is outside, and the island that sat in it is now nested in the shell
    assert_eq!(kinds(&view), vec![HoleOutsideShell, NestedShells]);
}
