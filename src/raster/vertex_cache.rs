//! Each shared vertex transformed once a frame.
//!
//! A tree's fragments index one vertex pool (`bsp::store`): a mesh vertex is a corner of
//! about six triangles, and a point where a split cut an edge is a corner of both pieces.
//! The projector looks each pooled corner up here and transforms it into view space only
//! the first time a frame meets it. Lazily, not the whole pool up front: a front-to-back
//! frame that skips hidden subtrees never meets most of a city's vertices.

use glam::{DMat4, DVec3};

/// View-space positions of one vertex pool, each stamped with the frame that worked it out.
#[derive(Clone, Debug, Default)]
pub(super) struct VertexCache {
    /// The pool the cache is bound to this frame (its address and length), if any.
    bound: Option<(usize, usize)>,
    /// Whether the cache was bound during the current frame: a second pool in the same
    /// frame (a moving object's, say) is transformed without it.
    bound_this_frame: bool,
    frame: u32,
    stamps: Vec<u32>,
    positions: Vec<DVec3>,
}

impl VertexCache {
    /// Starts a new frame: every cached position is out of date.
    pub(super) fn next_frame(&mut self) {
        self.bound_this_frame = false;
        self.frame = self.frame.wrapping_add(1);
        if self.frame == 0 {
            // After 2^32 frames the stamps could match again: forget them.
            self.stamps.fill(0);
            self.frame = 1;
        }
    }

    /// Vertex `index` of `pool` in view space, transformed by `view` at most once a frame.
    #[inline]
    pub(super) fn view_position(&mut self, pool: &[DVec3], index: u32, view: &DMat4) -> DVec3 {
        let i = index as usize;
        if !self.binds(pool) {
            return view.transform_point3(pool[i]);
        }
        if self.stamps[i] == self.frame {
            return self.positions[i];
        }
        let position = view.transform_point3(pool[i]);
        self.stamps[i] = self.frame;
        self.positions[i] = position;
        position
    }

    /// Whether the cache holds `pool`'s positions, binding it to `pool` if this frame has
    /// not bound it yet.
    #[inline]
    fn binds(&mut self, pool: &[DVec3]) -> bool {
        let key = (pool.as_ptr() as usize, pool.len());
        if self.bound == Some(key) && self.bound_this_frame {
            return true;
        }
        if self.bound_this_frame {
            return false;
        }
        self.bound_this_frame = true;
        if self.bound != Some(key) {
            self.bound = Some(key);
            self.stamps.clear();
            self.stamps.resize(pool.len(), 0);
            self.positions.resize(pool.len(), DVec3::ZERO);
            if self.frame == 0 {
                self.frame = 1;
            }
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Asserts that the cache gives exactly the transformed vertex.
    fn assert_exact(cache: &mut VertexCache, pool: &[DVec3], index: u32, view: &DMat4) {
        let expected = view.transform_point3(pool[index as usize]);
        assert_eq!(cache.view_position(pool, index, view), expected);
    }

    #[test]
    fn positions_are_exact_and_follow_the_frame() {
        let pool = [DVec3::new(1.0, 2.0, 3.0), DVec3::new(-4.0, 0.5, 9.0)];
        let other = [DVec3::new(7.0, 7.0, 7.0)];
        let first = DMat4::from_translation(DVec3::new(0.1, 0.2, 0.3));
        let second = DMat4::from_rotation_y(0.7);
        let mut cache = VertexCache::default();
        cache.next_frame();
        // The first look-up of a frame transforms, the second reads the cache; a second
        // pool in the same frame is transformed, not cached, and leaves the first one's.
        for (pool, index) in [(&pool[..], 1), (&pool, 1), (&other, 0), (&pool, 1)] {
            assert_exact(&mut cache, pool, index, &first);
        }
        // The next frame's camera is not served the last frame's positions.
        cache.next_frame();
        for index in [1, 0] {
            assert_exact(&mut cache, &pool, index, &second);
        }
    }
}
