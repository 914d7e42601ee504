//! Two offset circles of `n` vertices each, intersected `reps` times: a profiling target
//! (`cargo run --release --example circles -- 100000 5`).

use geom_kernel::{boolean, BoolOp, Operand, Options, RingsView};
use std::time::Instant;

fn circle(n: usize, cx: f64) -> Vec<[f64; 2]> {
    (0..n)
        .map(|i| {
            let t = i as f64 / n as f64 * std::f64::consts::TAU;
            [cx + t.cos(), t.sin()]
        })
        .collect()
}

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(100_000);
    let reps: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(5);
    let (a, b) = (circle(n, 0.0), circle(n, 0.5));
    let offsets = [0, n as i64];
    let view = |c| RingsView {
        coords: c,
        ring_offsets: &offsets,
        polygon_offsets: &[0, 1],
    };
    for _ in 0..reps {
        let t = Instant::now();
        let out = boolean(
            BoolOp::Intersection,
            &Operand::new(view(&a)),
            &Operand::new(view(&b)),
            &Options::default(),
        )
        .expect("circles intersect");
        println!("{n}: {:?} area {}", t.elapsed(), out.polygons.area());
    }
}
