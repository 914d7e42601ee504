//! Which shells' boxes contain a hole's box: a static bounding-box tree over the shells.
//!
//! Built once per assembly by median splits of the box centres along the wider axis
//! (a k-d tree of boxes, each node holding the union of its boxes), so a query visits
//! only nodes whose box contains the hole's box: every box below a node lies inside
//! the node's box, so a node that does not contain the query holds no candidate. On
//! answers with many shells and many holes this replaces a scan of every shell box per
//! hole (quadratic) with about a logarithmic descent per hole plus its candidates.

/// A box on the grid: `[min x, min y, max x, max y]`.
pub(super) type GridBox = [i64; 4];

/// Leaves hold up to this many boxes, scanned directly.
const LEAF: usize = 8;

/// A node of the tree: its boxes are `order[start..end]`, and `children` (when not a
/// leaf) are the nodes of the two halves.
#[derive(Debug, Clone, Copy)]
struct Node {
    bbox: GridBox,
    start: u32,
    end: u32,
    children: Option<(u32, u32)>,
}

/// The boxes, their ids in tree order, and the nodes (the root first).
#[derive(Debug, Clone)]
pub(super) struct ShellIndex {
    boxes: Vec<GridBox>,
    order: Vec<u32>,
    nodes: Vec<Node>,
}

fn contains(outer: &GridBox, inner: &GridBox) -> bool {
    outer[0] <= inner[0] && outer[1] <= inner[1] && outer[2] >= inner[2] && outer[3] >= inner[3]
}

fn union(boxes: &[GridBox], ids: &[u32]) -> GridBox {
    ids.iter()
        .fold([i64::MAX, i64::MAX, i64::MIN, i64::MIN], |u, &i| {
            let b = boxes[i as usize];
            [
                u[0].min(b[0]),
                u[1].min(b[1]),
                u[2].max(b[2]),
                u[3].max(b[3]),
            ]
        })
}

impl ShellIndex {
    /// Indexes `boxes`; their positions are the ids that queries report.
    pub(super) fn new(boxes: Vec<GridBox>) -> ShellIndex {
        let mut index = ShellIndex {
            order: (0..boxes.len() as u32).collect(),
            boxes,
            nodes: Vec::new(),
        };
        if !index.order.is_empty() {
            index.build(0, index.order.len());
        }
        index
    }

    /// Builds the node of `order[start..end]` and its subtree; returns its position.
    fn build(&mut self, start: usize, end: usize) -> u32 {
        let bbox = union(&self.boxes, &self.order[start..end]);
        let at = self.nodes.len() as u32;
        self.nodes.push(Node {
            bbox,
            start: start as u32,
            end: end as u32,
            children: None,
        });
        if end - start > LEAF {
            // Centres doubled (sums), in i128: grid coordinates reach 2^60.
            let axis = if (bbox[2] as i128 - bbox[0] as i128) >= (bbox[3] as i128 - bbox[1] as i128)
            {
                0
            } else {
                1
            };
            let boxes = &self.boxes;
            let mid = start + (end - start) / 2;
            self.order[start..end].select_nth_unstable_by_key(mid - start, |&i| {
                let b = boxes[i as usize];
                b[axis] as i128 + b[axis + 2] as i128
            });
            let left = self.build(start, mid);
            let right = self.build(mid, end);
            self.nodes[at as usize].children = Some((left, right));
        }
        at
    }

    /// Appends to `out` the id of every box that contains `query` (in no set order).
    pub(super) fn containing(&self, query: &GridBox, out: &mut Vec<usize>) {
        if self.nodes.is_empty() {
            return;
        }
        let mut stack = vec![0u32];
        while let Some(n) = stack.pop() {
            let node = &self.nodes[n as usize];
            if !contains(&node.bbox, query) {
                continue;
            }
            match node.children {
                Some((left, right)) => stack.extend([left, right]),
                None => out.extend(
                    self.order[node.start as usize..node.end as usize]
                        .iter()
                        .map(|&i| i as usize)
                        .filter(|&i| contains(&self.boxes[i], query)),
                ),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_rng::uniform;

    #[test]
    fn finds_exactly_the_boxes_a_scan_finds() {
        let mut next = uniform(7);
        let mut random_box = |span: i64| {
            let (x, y) = (next(1000), next(1000));
            let (w, h) = (1 + next(span), 1 + next(span));
            [x, y, x + w, y + h]
        };
        let boxes: Vec<GridBox> = (0..500).map(|_| random_box(400)).collect();
        let index = ShellIndex::new(boxes.clone());
        let mut found = Vec::new();
        for _ in 0..500 {
            let query = random_box(40);
            found.clear();
            index.containing(&query, &mut found);
            found.sort_unstable();
            let scanned: Vec<usize> = (0..boxes.len())
                .filter(|&i| contains(&boxes[i], &query))
                .collect();
            assert_eq!(found, scanned, "{query:?}");
        }
    }

    #[test]
    fn empty_index_finds_nothing() {
        let mut found = Vec::new();
        ShellIndex::new(Vec::new()).containing(&[0, 0, 1, 1], &mut found);
        assert!(found.is_empty());
    }
}
