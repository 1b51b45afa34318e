//! Checking that a tree is well formed: the invariants every build must keep.

use std::collections::HashMap;

use super::{BspTree, Fragments, NodeId};
use crate::geom::{Classification, Facing, Plane, Polygon, PolygonRef};

/// A broken tree invariant, with enough detail to find it.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ValidationError {
    /// A node is unreachable, reachable twice, or its child index is out of range.
    #[error("node {0}: {1}")]
    Structure(u32, String),
    /// A fragment lies on the wrong side of an ancestor's plane.
    #[error(
        "node {node}: fragment of face {face} is {distance:e} on the wrong side of node {ancestor}'s plane"
    )]
    WrongSide {
        /// The node holding the fragment.
        node: u32,
        /// The ancestor whose plane it violates.
        ancestor: u32,
        /// The fragment's face id.
        face: u32,
        /// How far past the tolerance the worst vertex is.
        distance: f64,
    },
    /// A fragment stored at a node does not lie in the node's plane, or sits in the wrong
    /// facing group.
    #[error("node {node}: fragment of face {face} is not {expected} in the node's plane")]
    NotCoplanar {
        /// The node.
        node: u32,
        /// The fragment's face id.
        face: u32,
        /// What it should have been.
        expected: &'static str,
    },
    /// The fragments of a face do not add up to the face's area.
    #[error("face {face}: fragments cover {fragments} but the face's area is {input}")]
    AreaMismatch {
        /// The face id.
        face: u32,
        /// The summed fragment area.
        fragments: f64,
        /// The summed input polygon area.
        input: f64,
    },
}

impl BspTree {
    /// Checks the tree's invariants:
    ///
    /// - every node is reached exactly once from the root, depths count from 0, fragment
    ///   runs tile the fragment array;
    /// - each node's fragments lie in its plane (within tolerance), same-facing ones first;
    /// - every fragment in a front subtree lies on the front side (within tolerance) of every
    ///   ancestor's plane, and likewise for back subtrees.
    ///
    /// Cost: fragments times depth.
    pub fn validate(&self) -> Result<(), ValidationError> {
        self.validate_structure()?;
        let Some(root) = self.root() else {
            return Ok(());
        };
        // Depth-first with an explicit stack. `path` holds the ancestors of the node being
        // checked, each with whether the node lies in its front subtree; a stack entry
        // carries its parent's entry, and the path is cut back to the entry's depth.
        let mut path: Vec<(NodeId, bool)> = Vec::new();
        let mut stack = vec![(root, 0usize, None::<(NodeId, bool)>)];
        while let Some((id, depth, parent)) = stack.pop() {
            path.truncate(depth.saturating_sub(1));
            path.extend(parent);
            self.check_node(id, &path)?;
            let node = self.node(id);
            if let Some(back) = node.back() {
                stack.push((back, depth + 1, Some((id, false))));
            }
            if let Some(front) = node.front() {
                stack.push((front, depth + 1, Some((id, true))));
            }
        }
        Ok(())
    }

    /// Panics with the first broken invariant; for tests, after every build.
    ///
    /// # Panics
    /// If [`validate`](Self::validate) finds a problem.
    pub fn assert_well_formed(&self) {
        if let Err(e) = self.validate() {
            panic!("BSP tree is not well formed: {e}");
        }
    }

    /// Checks that the fragments of each face cover exactly the area of the input
    /// polygons of that face (to a relative `1e-9` plus rounding).
    pub fn validate_coverage(&self, input: &[Polygon]) -> Result<(), ValidationError> {
        let mut sums: HashMap<u32, (f64, f64)> = HashMap::new();
        for p in input {
            sums.entry(p.face().0).or_default().1 += p.area();
        }
        for f in self.fragments() {
            sums.entry(f.face().0).or_default().0 += f.area();
        }
        let mut faces: Vec<_> = sums.into_iter().collect();
        faces.sort_unstable_by_key(|(face, _)| *face);
        for (face, (fragments, input)) in faces {
            let slack = 1e-9 * input.max(fragments) + 1e-12 * self.tolerance.get();
            if (fragments - input).abs() > slack {
                return Err(ValidationError::AreaMismatch {
                    face,
                    fragments,
                    input,
                });
            }
        }
        Ok(())
    }

    /// Checks only the tree's shape: every node reached exactly once from the root,
    /// depths counting from 0, fragment runs tiling the fragment array, no empty leaf.
    /// Linear in the nodes, for trees too deep for [`validate`](Self::validate).
    pub fn validate_structure(&self) -> Result<(), ValidationError> {
        let structure = |id: u32, what: String| Err(ValidationError::Structure(id, what));
        let mut seen = vec![false; self.nodes.len()];
        let mut next_fragment = 0u32;
        let mut order: Vec<&super::Node> = self.nodes.iter().collect();
        order.sort_by_key(|n| n.start);
        for node in order {
            if node.start != next_fragment || node.same_end < node.start || node.end < node.same_end
            {
                return structure(0, "fragment runs do not tile the fragment array".into());
            }
            next_fragment = node.end;
        }
        if next_fragment as usize != self.fragment_count() {
            return structure(0, "fragment runs do not cover every fragment".into());
        }
        let Some(root) = self.root() else {
            return Ok(());
        };
        let mut stack = vec![(root, 0u32)];
        while let Some((id, depth)) = stack.pop() {
            let Some(node) = self.nodes.get(id.index()) else {
                return structure(id.0, "child index out of range".into());
            };
            if std::mem::replace(&mut seen[id.index()], true) {
                return structure(id.0, "reached twice".into());
            }
            if node.depth != depth {
                return structure(id.0, format!("depth {} but reached at {depth}", node.depth));
            }
            // Only a free plane holds no fragment, and it divides something.
            if node.start == node.end && node.front().is_none() && node.back().is_none() {
                return structure(id.0, "a leaf that holds no fragment".into());
            }
            stack.extend(
                node.front()
                    .iter()
                    .chain(&node.back())
                    .map(|&c| (c, depth + 1)),
            );
        }
        match seen.iter().position(|&s| !s) {
            Some(unreached) => structure(unreached as u32, "unreachable from the root".into()),
            None => Ok(()),
        }
    }

    fn check_node(&self, id: NodeId, path: &[(NodeId, bool)]) -> Result<(), ValidationError> {
        let node = self.node(id);
        let tolerance = self.tolerance;
        for (range, facing, expected) in [
            (node.same_facing(), Facing::Same, "same-facing"),
            (node.opposite_facing(), Facing::Opposite, "opposite-facing"),
        ] {
            for fragment in Fragments::new(&self.store, range) {
                if fragment.classify(self.node_plane(id), tolerance)
                    != Classification::Coplanar(facing)
                {
                    return Err(ValidationError::NotCoplanar {
                        node: id.0,
                        face: fragment.face().0,
                        expected,
                    });
                }
            }
        }
        for &(ancestor, in_front) in path {
            let plane = *self.node_plane(ancestor);
            for fragment in self.node_fragments(id) {
                let overshoot =
                    wrong_side_overshoot(fragment, &plane, in_front, self.tolerance.get());
                if overshoot > 0.0 {
                    return Err(ValidationError::WrongSide {
                        node: id.0,
                        ancestor: ancestor.0,
                        face: fragment.face().0,
                        distance: overshoot,
                    });
                }
            }
        }
        Ok(())
    }
}

/// How far the fragment's worst vertex is past the tolerance on the wrong side of `plane`
/// (zero or negative if none is). Split vertices are interpolated, so a vertex of a piece
/// may sit a few rounding errors beyond a vertex of its parent: the check allows that.
fn wrong_side_overshoot(fragment: PolygonRef<'_>, plane: &Plane, in_front: bool, eps: f64) -> f64 {
    let sign = if in_front { 1.0 } else { -1.0 };
    fragment
        .vertices()
        .map(|v| {
            let rounding = 16.0 * f64::EPSILON * (v.abs().max_element() + plane.d().abs());
            -sign * plane.signed_distance(v) - eps - rounding
        })
        .fold(f64::NEG_INFINITY, f64::max)
}
