//! Each shared vertex transformed once a frame.
//!
//! A tree's fragments index one vertex pool (`bsp::store`): a mesh vertex is a corner of
//! about six triangles, and a point where a split cut an edge is a corner of both pieces.
//! The projector looks each pooled corner up here and works out what it needs of it (its
//! view-space position and, where no clipping plane leaves it outside, its screen position)
//! only the first time a frame meets it. Lazily, not the whole pool up front: a
//! front-to-back frame that skips hidden subtrees never meets most of a city's vertices.

use glam::DVec3;

/// What was worked out for each vertex of one vertex pool, each stamped with the frame
/// that worked it out.
#[derive(Clone, Debug, Default)]
pub(super) struct VertexCache<T> {
    /// The pool the cache is bound to this frame (its address and length), if any.
    bound: Option<(usize, usize)>,
    /// Whether the cache was bound during the current frame: a second pool in the same
    /// frame (a moving object's, say) is transformed without it.
    bound_this_frame: bool,
    frame: u32,
    stamps: Vec<u32>,
    values: Vec<T>,
}

impl<T: Copy + Default> VertexCache<T> {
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

    /// What `work` makes of vertex `index` of `pool`, worked out at most once a frame
    /// (the frame's camera is `work`'s to know: the same every call of a frame).
    #[inline]
    pub(super) fn get(&mut self, pool: &[DVec3], index: u32, work: impl FnOnce(DVec3) -> T) -> T {
        let i = index as usize;
        if !self.binds(pool) {
            return work(pool[i]);
        }
        if self.stamps[i] == self.frame {
            return self.values[i];
        }
        let value = work(pool[i]);
        self.stamps[i] = self.frame;
        self.values[i] = value;
        value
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
            self.values.resize(pool.len(), T::default());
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
    use glam::DMat4;

    /// Asserts that the cache gives exactly the transformed vertex.
    fn assert_exact(cache: &mut VertexCache<DVec3>, pool: &[DVec3], index: u32, view: &DMat4) {
        let expected = view.transform_point3(pool[index as usize]);
        let got = cache.get(pool, index, |p| view.transform_point3(p));
        assert_eq!(got, expected);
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
