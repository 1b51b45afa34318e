//! What each edge of a projected polygon is: a value the projection carries along with
//! each vertex and the edge sinks read. Kept apart from `edges.rs` (which classifies edges
//! and draws outlines from projected frames) so that projection does not import it.

/// What one edge of a polygon is (the edge from a vertex to the next), as bits.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct EdgeFlags(u8);

impl EdgeFlags {
    /// Neither: an edge made by clipping to the view volume.
    pub const NONE: EdgeFlags = EdgeFlags(0);
    /// On the outline of the face the polygon came from.
    pub const OUTLINE: EdgeFlags = EdgeFlags(1);
    /// Inside the picture of one surface: the polygon on the other side faces the eye the
    /// same way (another piece of its face, or the next face of the mesh), so the edge is
    /// no contour and background must not show through it.
    pub const SEAM: EdgeFlags = EdgeFlags(2);

    /// Both sets of bits.
    #[must_use]
    pub const fn union(self, other: EdgeFlags) -> EdgeFlags {
        EdgeFlags(self.0 | other.0)
    }

    /// Whether the edge is on its face's outline.
    #[must_use]
    pub const fn is_outline(self) -> bool {
        self.0 & Self::OUTLINE.0 != 0
    }

    /// Whether the edge is a seam inside one surface.
    #[must_use]
    pub const fn is_seam(self) -> bool {
        self.0 & Self::SEAM.0 != 0
    }
}
