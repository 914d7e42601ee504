//! The black against the white cells of an `m` x `m` checkerboard, one operation `reps`
//! times: a profiling target for shared edges
//! (`cargo run --release --example checkerboard -- 100 30 union`).

use geom_kernel::{boolean, BoolOp, Operand, Options, RingsView};
use std::time::Instant;

/// The cells of one colour as one-ring polygons in the flat layout.
struct Cells {
    coords: Vec<[f64; 2]>,
    ring_offsets: Vec<i64>,
    polygon_offsets: Vec<i64>,
}

fn cells(m: usize, colour: usize) -> Cells {
    let mut out = Cells {
        coords: Vec::new(),
        ring_offsets: vec![0],
        polygon_offsets: vec![0],
    };
    for j in 0..m {
        for i in 0..m {
            if (i + j) % 2 != colour {
                continue;
            }
            let (x, y) = (i as f64, j as f64);
            out.coords
                .extend([[x, y], [x + 1.0, y], [x + 1.0, y + 1.0], [x, y + 1.0]]);
            out.ring_offsets.push(out.coords.len() as i64);
            out.polygon_offsets.push(out.ring_offsets.len() as i64 - 1);
        }
    }
    out
}

fn operand(c: &Cells) -> Operand<'_> {
    Operand::new(RingsView {
        coords: &c.coords,
        ring_offsets: &c.ring_offsets,
        polygon_offsets: &c.polygon_offsets,
    })
}

fn main() {
    let mut args = std::env::args().skip(1);
    let m: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(100);
    let reps: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(30);
    let op = match args.next().as_deref() {
        Some("intersection") => BoolOp::Intersection,
        Some("difference") => BoolOp::Difference,
        Some("xor") => BoolOp::Xor,
        _ => BoolOp::Union,
    };
    let (black, white) = (cells(m, 0), cells(m, 1));
    let (a, b) = (operand(&black), operand(&white));
    for _ in 0..reps {
        let t = Instant::now();
        let out = boolean(op, &a, &b, &Options::default()).expect("valid cells");
        println!("{m}x{m}: {:?} area {}", t.elapsed(), out.polygons.area());
    }
}
