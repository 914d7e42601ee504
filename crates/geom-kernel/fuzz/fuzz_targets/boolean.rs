//! Fuzz target: any two operands, any operation and fill rules. The kernel must not
//! panic, must answer valid input with valid output (its own exact validator, RFC 7946
//! winding included), and the area identities must hold.
//!
//! Run: `cargo +nightly fuzz run boolean fuzz/corpus/boolean fuzz/seeds/boolean --
//! -max_total_time=60` in crates/geom-kernel (see `fuzz/README.md`).
#![no_main]

use geom_kernel::{boolean, validate, BoolOp, FillRule, Operand, Options, RingsView};
use libfuzzer_sys::fuzz_target;

/// Operand buffers decoded from fuzz bytes: small integer coordinates (so structured
/// degeneracies — shared edges, collinear runs, repeated points — are common), scaled
/// by a power of two or a non-dyadic factor.
struct Decoded {
    coords: Vec<[f64; 2]>,
    rings: Vec<i64>,
    polygons: Vec<i64>,
}

fn decode(bytes: &[u8], scale: f64) -> Decoded {
    let mut d = Decoded { coords: vec![], rings: vec![0], polygons: vec![0] };
    let mut it = bytes.chunks_exact(2);
    while let Some(head) = it.next() {
        let n = 3 + (head[0] % 8) as usize;
        let new_polygon = head[1] & 1 == 0 || d.rings.len() == 1;
        if new_polygon && d.rings.len() > 1 {
            d.polygons.push(d.rings.len() as i64 - 1);
        }
        for c in it.by_ref().take(n) {
            d.coords.push([(c[0] % 16) as f64 * scale, (c[1] % 16) as f64 * scale]);
        }
        d.rings.push(d.coords.len() as i64);
    }
    if d.rings.len() > 1 {
        d.polygons.push(d.rings.len() as i64 - 1);
    }
    d
}

fn view(d: &Decoded) -> RingsView<'_> {
    RingsView { coords: &d.coords, ring_offsets: &d.rings, polygon_offsets: &d.polygons }
}

/// The area of `o` computed with a degenerate ring at `other`'s largest coordinates.
fn area_beside(o: &Operand<'_>, other: &Decoded, opts: &Options) -> f64 {
    let m = other.coords.iter().fold([0.0f64; 2], |m, c| [m[0].max(c[0].abs()), m[1].max(c[1].abs())]);
    let anchor = [m, m];
    let view = RingsView { coords: &anchor, ring_offsets: &[0, 2], polygon_offsets: &[0, 1] };
    boolean(BoolOp::Union, o, &Operand::new(view), opts).expect("finite input").polygons.area()
}

fn fill(b: u8) -> Option<FillRule> {
    [None, Some(FillRule::EvenOdd), Some(FillRule::NonZero), Some(FillRule::Positive), Some(FillRule::Negative)]
        [(b % 5) as usize]
}

fuzz_target!(|data: &[u8]| {
    if data.len() < 4 {
        return;
    }
    let (head, rest) = data.split_at(4);
    let split = (head[0] as usize * rest.len()) / 256;
    let scale = [1.0, 0.1, 1e-9, 3.7e12][(head[1] % 4) as usize];
    let (a, b) = (decode(&rest[..split], scale), decode(&rest[split..], scale));
    let (fa, fb) = (fill(head[2]), fill(head[3]));
    let (oa, ob) = (Operand::new(view(&a)).with_fill(fa), Operand::new(view(&b)).with_fill(fb));
    let opts = Options::default();
    let mut areas = [0.0; 4];
    for (k, op) in [BoolOp::Union, BoolOp::Intersection, BoolOp::Difference, BoolOp::Xor].into_iter().enumerate() {
        let out = boolean(op, &oa, &ob, &opts).expect("finite input on a fitted grid has an answer");
        let mp = &out.polygons;
        let v = RingsView { coords: &mp.coords, ring_offsets: &mp.ring_offsets, polygon_offsets: &mp.polygon_offsets };
        let problems = validate(&v, true).expect("output validates");
        assert!(problems.is_empty(), "{op:?} output invalid: {problems:?}");
        areas[k] = mp.area();
    }
    // |A| and |B| on the grid of the pair: the grid is fitted to the largest coordinates of
    // the operands of a call, so each is measured beside a degenerate ring (which bounds
    // nothing) at the other's largest coordinates.
    let (aa, ab) = (area_beside(&oa, &b, &opts), area_beside(&ob, &a, &opts));
    let [u, i, d, x] = areas;
    // Rounding moves areas by ~1e-13 scale²; any missing or extra face is far larger.
    let tol = 1e-9 * (aa + ab) + 1e-9 * scale * scale;
    assert!((u + i - aa - ab).abs() <= tol, "|A∪B| + |A∩B| = |A| + |B|: {u} + {i} vs {aa} + {ab}");
    assert!((x - (u - i)).abs() <= tol, "xor = union - intersection: {x} vs {u} - {i}");
    assert!((d - (aa - i)).abs() <= tol, "difference = |A| - |A∩B|: {d} vs {aa} - {i}");
});
