//! Kernel-only benches of the benchmark families of `benchmarks/families.py`, generated
//! here with a seeded SplitMix64 (the same shapes, not the same coordinates: Python
//! draws from numpy's PCG64). No Python, no conversion: `geom_kernel::boolean` on flat
//! coordinate slices, as the extension calls it.
//!
//! Each family's group times `geom` and, beside it on the same float inputs, the
//! `i_overlay` crate (iOverlay, the integer-grid clipper georust/geo moved to) under the
//! non-zero rule: the benchmark ids are `geom/<op>/<size>` and `ioverlay/<op>/<size>`.
//! iOverlay is a peer here only, a dev-dependency of this bench.
//!
//! ```sh
//! cargo bench -p geom-kernel --bench families            # every family, two sizes
//! cargo bench -p geom-kernel --bench families -- circles # one family
//! cargo bench -p geom-kernel --bench families -- 'checkerboard/.*/union' # both engines
//! cargo bench -p geom-kernel --bench families -- --quick # criterion's quick mode
//! ```

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use geom_kernel::{boolean, BoolOp, Operand, Options, RingsView};
use i_overlay::core::fill_rule::FillRule as PeerFill;
use i_overlay::core::overlay_rule::OverlayRule;
use i_overlay::float::single::SingleFloatOverlay;
use std::f64::consts::TAU;
use std::hint::black_box;
use std::time::Duration;

/// SplitMix64 (Steele, Lea and Flood, OOPSLA 2014): tiny, seedable, good enough here.
struct Rng(u64);

impl Rng {
    fn new(family: &str, size: usize) -> Self {
        let mut seed = 0x9E37_79B9_7F4A_7C15_u64 ^ size as u64;
        for byte in family.bytes() {
            seed = seed.rotate_left(5) ^ u64::from(byte);
        }
        Rng(seed)
    }

    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1_u64 << 53) as f64
    }

    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// Standard normal (Box–Muller).
    fn normal(&mut self) -> f64 {
        let u = 1.0 - self.unit();
        let v = self.unit();
        (-2.0 * u.ln()).sqrt() * (TAU * v).cos()
    }
}

/// Polygons in the flat layout of `RingsView` (open rings, RFC 7946 winding).
#[derive(Default)]
struct Polygons {
    coords: Vec<[f64; 2]>,
    ring_offsets: Vec<i64>,
    polygon_offsets: Vec<i64>,
}

impl Polygons {
    fn new() -> Self {
        Polygons {
            coords: Vec::new(),
            ring_offsets: vec![0],
            polygon_offsets: vec![0],
        }
    }

    fn single(ring: Vec<[f64; 2]>) -> Self {
        let mut p = Polygons::new();
        p.push_polygon(&[ring]);
        p
    }

    fn push_polygon(&mut self, rings: &[Vec<[f64; 2]>]) {
        for ring in rings {
            self.coords.extend_from_slice(ring);
            self.ring_offsets.push(self.coords.len() as i64);
        }
        self.polygon_offsets
            .push(self.ring_offsets.len() as i64 - 1);
    }

    fn view(&self) -> RingsView<'_> {
        RingsView {
            coords: &self.coords,
            ring_offsets: &self.ring_offsets,
            polygon_offsets: &self.polygon_offsets,
        }
    }

    /// The same polygons as iOverlay's shapes (each a list of contours, shell first):
    /// the rings follow RFC 7946, so the non-zero rule reads the same regions.
    fn shapes(&self) -> Vec<Vec<Vec<[f64; 2]>>> {
        self.polygon_offsets
            .windows(2)
            .map(|p| {
                (p[0] as usize..p[1] as usize)
                    .map(|r| {
                        let (s, e) = (self.ring_offsets[r], self.ring_offsets[r + 1]);
                        self.coords[s as usize..e as usize].to_vec()
                    })
                    .collect()
            })
            .collect()
    }
}

fn polar(theta: f64, r: f64, cx: f64, cy: f64) -> [f64; 2] {
    [cx + r * theta.cos(), cy + r * theta.sin()]
}

fn star(g: &mut Rng, n: usize, cx: f64, cy: f64) -> Vec<[f64; 2]> {
    (0..n)
        .map(|i| {
            let theta = TAU * (i as f64 + 0.8 * g.unit()) / n as f64;
            polar(theta, g.uniform(0.25, 1.0), cx, cy)
        })
        .collect()
}

fn blob(g: &mut Rng, n: usize, cx: f64, cy: f64) -> Vec<[f64; 2]> {
    let harmonics: Vec<(f64, f64)> = (1..=6)
        .map(|k| (g.uniform(0.0, 0.25 / k as f64), g.unit() * TAU))
        .collect();
    let start = g.unit() * TAU / n as f64;
    (0..n)
        .map(|i| {
            let theta = TAU * i as f64 / n as f64 + start;
            let r = 1.0
                + harmonics
                    .iter()
                    .enumerate()
                    .map(|(k, (a, phase))| a * ((k + 1) as f64 * theta + phase).cos())
                    .sum::<f64>();
            polar(theta, r, cx, cy)
        })
        .collect()
}

/// Log-radius is fractional Brownian noise: midpoint displacement on a periodic
/// sequence, amplitude halving by 2^-0.75 per level (Hurst exponent 0.75), then scaled to
/// a standard deviation of 0.35 and resampled to `n` equal angles. Star-shaped: simple.
fn coastline(g: &mut Rng, n: usize, cx: f64, cy: f64) -> Vec<[f64; 2]> {
    let mut noise = vec![0.0; 4];
    for value in noise.iter_mut() {
        *value = g.normal();
    }
    let mut amplitude = 1.0;
    while noise.len() < n {
        amplitude *= 2.0_f64.powf(-0.75);
        let len = noise.len();
        let mut next = Vec::with_capacity(2 * len);
        for i in 0..len {
            next.push(noise[i]);
            next.push((noise[i] + noise[(i + 1) % len]) / 2.0 + amplitude * g.normal());
        }
        noise = next;
    }
    let mean = noise.iter().sum::<f64>() / noise.len() as f64;
    let std = (noise.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / noise.len() as f64).sqrt();
    let len = noise.len();
    (0..n)
        .map(|i| {
            let value = noise[i * len / n];
            polar(
                TAU * i as f64 / n as f64,
                (0.35 * (value - mean) / std).exp(),
                cx,
                cy,
            )
        })
        .collect()
}

fn circle(n: usize, radius: f64, cx: f64, cy: f64, phase: f64) -> Vec<[f64; 2]> {
    (0..n)
        .map(|i| polar(TAU * (i as f64 + phase) / n as f64, radius, cx, cy))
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

fn rotate(points: &[[f64; 2]], angle: f64, cx: f64, cy: f64) -> Vec<[f64; 2]> {
    let (s, c) = angle.sin_cos();
    points
        .iter()
        .map(|&[x, y]| {
            let (dx, dy) = (x - cx, y - cy);
            [cx + c * dx - s * dy, cy + s * dx + c * dy]
        })
        .collect()
}

fn translate(points: Vec<[f64; 2]>, by: f64) -> Vec<[f64; 2]> {
    points.into_iter().map(|[x, y]| [x + by, y + by]).collect()
}

/// The families of `benchmarks/families.py`: operands `(a, b)` of one at a size.
fn family(name: &str, size: usize) -> (Polygons, Polygons) {
    let mut g = Rng::new(name, size);
    match name {
        "stars" => {
            let a = star(&mut g, size, 0.0, 0.0);
            (
                Polygons::single(a),
                Polygons::single(star(&mut g, size, 0.15, 0.1)),
            )
        }
        "blobs" => {
            let a = blob(&mut g, size, 0.0, 0.0);
            (
                Polygons::single(a),
                Polygons::single(blob(&mut g, size, 0.4, 0.2)),
            )
        }
        "coastlines" => {
            let a = coastline(&mut g, size, 0.0, 0.0);
            let b = coastline(&mut g, size, 0.3, 0.2);
            (Polygons::single(a), Polygons::single(b))
        }
        "circles" => {
            let phase = g.unit();
            (
                Polygons::single(circle(size, 1.0, 0.0, 0.0, 0.0)),
                Polygons::single(circle(size, 1.0, 0.5, 0.25, phase)),
            )
        }
        "grid" => {
            let m = ((size as f64).sqrt().round() as usize).max(1);
            let mut a = Polygons::new();
            for j in 0..m {
                for i in 0..m {
                    a.push_polygon(&[square(i as f64, j as f64, 0.7)]);
                }
            }
            let centre = m as f64 / 2.0 + g.uniform(-0.1, 0.1);
            let side = 0.75 * m as f64;
            let big = square(centre - side / 2.0, centre - side / 2.0, side);
            (a, Polygons::single(rotate(&big, 0.3, centre, centre)))
        }
        "holes" => {
            let m = ((size as f64 * 4.0 / std::f64::consts::PI).sqrt().ceil() as usize + 1).max(1);
            let spacing = 1.7 / m as f64;
            let mut rings = vec![circle(size.max(64), 1.0, 0.0, 0.0, 0.0)];
            'lattice: for j in 0..=m {
                for i in 0..=m {
                    let (x, y) = (-0.85 + i as f64 * spacing, -0.85 + j as f64 * spacing);
                    if x.hypot(y) >= 0.85 {
                        continue;
                    }
                    if rings.len() > size {
                        break 'lattice;
                    }
                    let x = x + g.uniform(-0.1, 0.1) * spacing;
                    let y = y + g.uniform(-0.1, 0.1) * spacing;
                    let mut hole = circle(8, 0.3 * spacing, x, y, g.unit());
                    hole.reverse();
                    rings.push(hole);
                }
            }
            let mut a = Polygons::new();
            a.push_polygon(&rings);
            let b: Vec<[f64; 2]> = star(&mut g, size.max(100), 0.1, 0.05)
                .into_iter()
                .map(|[x, y]| [1.1 * x, 1.1 * y])
                .collect();
            (a, Polygons::single(b))
        }
        "checkerboard" => {
            let m = ((size as f64).sqrt().round() as usize).max(2);
            let (mut black, mut white) = (Polygons::new(), Polygons::new());
            for j in 0..m {
                for i in 0..m {
                    let cell = [square(i as f64, j as f64, 1.0)];
                    if (i + j) % 2 == 0 {
                        black.push_polygon(&cell);
                    } else {
                        white.push_polygon(&cell);
                    }
                }
            }
            (black, white)
        }
        "rotated" => {
            let a = coastline(&mut g, size, 0.0, 0.0);
            let b = rotate(&a, 1e-9, 0.013, -0.007);
            (Polygons::single(a), Polygons::single(b))
        }
        "far" => {
            let a = translate(coastline(&mut g, size, 0.0, 0.0), 1e7);
            let b = translate(coastline(&mut g, size, 0.3, 0.2), 1e7);
            (Polygons::single(a), Polygons::single(b))
        }
        "fans" => {
            // Wedges of the unit disc through the origin, alternate ones in each operand.
            let n = (size + size % 2).max(2);
            let rim: Vec<[f64; 2]> = (0..n)
                .map(|k| {
                    polar(
                        (k as f64 + g.uniform(-0.3, 0.3)) * TAU / n as f64,
                        1.0,
                        0.0,
                        0.0,
                    )
                })
                .collect();
            let (mut a, mut b) = (Polygons::new(), Polygons::new());
            for k in 0..n {
                let wedge = [vec![[0.0, 0.0], rim[k], rim[(k + 1) % n]]];
                if k % 2 == 0 {
                    a.push_polygon(&wedge);
                } else {
                    b.push_polygon(&wedge);
                }
            }
            (a, b)
        }
        "many_holes" => {
            let m = ((size as f64).sqrt().round() as usize).max(1);
            let mut a = Polygons::new();
            for j in 0..m {
                for i in 0..m {
                    a.push_polygon(&[square(i as f64, j as f64, 0.6)]);
                }
            }
            (a, Polygons::single(square(-0.5, -0.5, m as f64 + 0.1)))
        }
        _ => unreachable!("unknown family {name}"),
    }
}

/// Two sizes per family: a small one and one near 10^4 vertices per operand (the
/// spiky stars are quadratic for every sweep, so they stop at 10^3; so do the fans, whose
/// edges all meet at one point, quadratic in geom's candidate pairs).
const FAMILIES: [(&str, [usize; 2]); 11] = [
    ("stars", [100, 1_000]),
    ("blobs", [1_000, 100_000]),
    ("coastlines", [1_000, 10_000]),
    ("circles", [10_000, 100_000]),
    ("grid", [100, 10_000]),
    ("holes", [10, 1_000]),
    ("checkerboard", [100, 10_000]),
    ("rotated", [100, 10_000]),
    ("far", [100, 10_000]),
    ("fans", [1_000, 2_000]),
    ("many_holes", [10_000, 40_000]),
];

const OPS: [(&str, BoolOp, OverlayRule); 4] = [
    ("union", BoolOp::Union, OverlayRule::Union),
    ("intersection", BoolOp::Intersection, OverlayRule::Intersect),
    ("difference", BoolOp::Difference, OverlayRule::Difference),
    ("xor", BoolOp::Xor, OverlayRule::Xor),
];

fn bench_families(c: &mut Criterion) {
    let options = Options::default();
    for (name, sizes) in FAMILIES {
        let mut group = c.benchmark_group(name);
        group
            .sample_size(10)
            .warm_up_time(Duration::from_millis(300))
            .measurement_time(Duration::from_secs(1));
        for size in sizes {
            let (a, b) = family(name, size);
            let (subject, clip) = (Operand::new(a.view()), Operand::new(b.view()));
            group.throughput(Throughput::Elements(
                (a.coords.len() + b.coords.len()) as u64,
            ));
            let (peer_a, peer_b) = (a.shapes(), b.shapes());
            for (op_name, op, rule) in OPS {
                let id = |engine: &str| BenchmarkId::new(format!("{engine}/{op_name}"), size);
                group.bench_with_input(id("geom"), &op, |bencher, &op| {
                    bencher.iter(|| {
                        boolean(op, black_box(&subject), black_box(&clip), &options)
                            .expect("the families are valid input")
                    })
                });
                group.bench_with_input(id("ioverlay"), &rule, |bencher, &rule| {
                    bencher.iter(|| {
                        black_box(&peer_a).overlay(black_box(&peer_b), rule, PeerFill::NonZero)
                    })
                });
            }
        }
        group.finish();
    }
}

/// Every family generates valid operands of the expected size (runs under `cargo test
/// --benches` too: criterion's `--test` mode runs each bench once).
fn check_families(_: &mut Criterion) {
    for (name, sizes) in FAMILIES {
        let (a, b) = family(name, sizes[0]);
        assert!(a.coords.len() >= 3 && b.coords.len() >= 3, "{name}");
        let area = |p: &Polygons| {
            boolean(
                BoolOp::Union,
                &Operand::new(p.view()),
                &Operand::new(p.view()),
                &Options::default(),
            )
            .map(|out| out.polygons.area())
        };
        assert!(
            area(&a).expect("a") > 0.0 && area(&b).expect("b") > 0.0,
            "{name}"
        );
    }
}

criterion_group!(benches, check_families, bench_families);
criterion_main!(benches);
