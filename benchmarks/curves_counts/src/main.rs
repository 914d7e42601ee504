//! Prints, as JSON, how many line segments kurbo and lyon_geom flatten each curve
//! into at each tolerance. Input on stdin: `{"tolerances": [...], "curves":
//! [{"name": ..., "points": [[x, y], ...]}]}` with three points for a quadratic
//! and four for a cubic.

use std::io::Read;

use kurbo::{BezPath, PathEl, Point};
use lyon_geom::{point, CubicBezierSegment, QuadraticBezierSegment};
use serde_json::{json, Value};

fn kurbo_count(points: &[Point], tolerance: f64) -> usize {
    let mut path = BezPath::new();
    path.move_to(points[0]);
    match points.len() {
        3 => path.quad_to(points[1], points[2]),
        _ => path.curve_to(points[1], points[2], points[3]),
    }
    let mut count = 0;
    kurbo::flatten(path.iter(), tolerance, |element| {
        if let PathEl::LineTo(_) = element {
            count += 1;
        }
    });
    count
}

fn lyon_count(points: &[Point], tolerance: f64) -> usize {
    let p = |k: usize| point(points[k].x, points[k].y);
    let mut count = 0;
    match points.len() {
        3 => QuadraticBezierSegment {
            from: p(0),
            ctrl: p(1),
            to: p(2),
        }
        .for_each_flattened(tolerance, &mut |_| count += 1),
        _ => CubicBezierSegment {
            from: p(0),
            ctrl1: p(1),
            ctrl2: p(2),
            to: p(3),
        }
        .for_each_flattened(tolerance, &mut |_| count += 1),
    }
    count
}

fn main() {
    let mut text = String::new();
    std::io::stdin().read_to_string(&mut text).expect("stdin");
    let input: Value = serde_json::from_str(&text).expect("JSON input");
    let tolerances: Vec<f64> = input["tolerances"]
        .as_array()
        .expect("tolerances")
        .iter()
        .filter_map(Value::as_f64)
        .collect();
    let mut out = Vec::new();
    for curve in input["curves"].as_array().expect("curves") {
        let points: Vec<Point> = curve["points"]
            .as_array()
            .expect("points")
            .iter()
            .map(|p| Point::new(p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
            .collect();
        let kurbo: Vec<usize> = tolerances
            .iter()
            .map(|&t| kurbo_count(&points, t))
            .collect();
        let lyon: Vec<usize> = tolerances.iter().map(|&t| lyon_count(&points, t)).collect();
        out.push(json!({"name": curve["name"], "kurbo": kurbo, "lyon": lyon}));
    }
    println!("{}", Value::Array(out));
}
