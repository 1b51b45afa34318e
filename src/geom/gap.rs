//! Gaps between things along the coordinate axes: where a plane normal to an axis passes
//! between two groups of them without cutting any.

use glam::DVec3;

use super::Plane;

/// A plane normal to a coordinate axis that passes between the items with as even a share
/// of them on each side as the gaps allow: the plane, and the index from which the items
/// (reordered in place along the plane's axis) lie in front of it. `None` when no gap
/// leaves an item on each side.
///
/// `extent(item, axis)` is an item's lowest and highest coordinate along axis `axis`
/// (0, 1, 2 for x, y, z). A gap counts where everything before it ends at least
/// `clearance` before everything after it begins; a negative clearance lets the two sides
/// overlap by up to its size (things that touch the plane within a tolerance). The plane
/// lies halfway across the gap.
///
/// Items are ordered along each axis by the middle of their extent: any two groups with a
/// gap between them are then each one run of that order, so every gap is found. Ties keep
/// the items' given order, so the answer depends on the items alone.
pub fn balanced_gap<T: Copy>(
    items: &mut [T],
    extent: impl Fn(&T, usize) -> (f64, f64),
    clearance: f64,
) -> Option<(Plane, usize)> {
    let n = items.len();
    // (unevenness, axis, plane offset, index), the most even gap so far.
    let mut best: Option<(usize, usize, f64, usize)> = None;
    let mut order: Vec<(f64, f64, f64, u32)> = Vec::with_capacity(n);
    let mut starts = vec![f64::INFINITY; n + 1];
    for axis in 0..3 {
        sort_along(items, &extent, axis, &mut order);
        for i in (0..n).rev() {
            starts[i] = starts[i + 1].min(order[i].1);
        }
        let mut reach = f64::NEG_INFINITY;
        for i in 1..n {
            reach = reach.max(order[i - 1].2);
            let unevenness = i.abs_diff(n - i);
            if starts[i] - reach >= clearance && best.is_none_or(|b| unevenness < b.0) {
                best = Some((unevenness, axis, (reach + starts[i]) / 2.0, i));
            }
        }
    }
    let (_, axis, at, index) = best?;
    sort_along(items, &extent, axis, &mut order);
    let sorted: Vec<T> = order.iter().map(|&(.., i)| items[i as usize]).collect();
    items.copy_from_slice(&sorted);
    Some((Plane::new(DVec3::AXES[axis], -at)?, index))
}

/// The items' (middle, lowest, highest, position) along one axis, ordered by the middle
/// and then by position.
fn sort_along<T>(
    items: &[T],
    extent: &impl Fn(&T, usize) -> (f64, f64),
    axis: usize,
    order: &mut Vec<(f64, f64, f64, u32)>,
) {
    order.clear();
    order.extend(items.iter().enumerate().map(|(i, item)| {
        let (lo, hi) = extent(item, axis);
        (0.5 * (lo + hi), lo, hi, i as u32)
    }));
    order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.3.cmp(&b.3)));
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Intervals along x; every item spans the same range on y and z, so only x has gaps.
    fn along_x(&(lo, hi): &(f64, f64), axis: usize) -> (f64, f64) {
        if axis == 0 { (lo, hi) } else { (0.0, 1.0) }
    }

    #[test]
    fn finds_the_most_even_gap() {
        let mut items = [(5.0, 6.0), (0.0, 1.0), (3.0, 4.0), (2.0, 3.0)];
        let (plane, front) = balanced_gap(&mut items, along_x, 0.0).expect("a gap");
        // Gaps at 1.5 (1 | 3 items), at 3 where two items touch (2 | 2), at 4.5 (3 | 1).
        assert_eq!(front, 2, "{items:?}");
        assert_eq!(items, [(0.0, 1.0), (2.0, 3.0), (3.0, 4.0), (5.0, 6.0)]);
        assert_eq!(plane.normal(), DVec3::X);
        assert!(plane.signed_distance(DVec3::new(3.0, 0.0, 0.0)).abs() < 1e-12);
    }

    #[test]
    fn clearance_decides_whether_touching_counts() {
        let mut touching = [(0.0, 1.0), (1.0, 2.0)];
        assert!(balanced_gap(&mut touching, along_x, 1e-9).is_none());
        assert!(balanced_gap(&mut touching, along_x, 0.0).is_some());
        let mut overlapping = [(0.0, 1.0 + 1e-7), (1.0, 2.0)];
        assert!(balanced_gap(&mut overlapping, along_x, 0.0).is_none());
        assert!(balanced_gap(&mut overlapping, along_x, -1e-6).is_some());
    }

    #[test]
    fn nested_items_have_no_gap() {
        let mut items = [(0.0, 10.0), (2.0, 3.0), (5.0, 6.0)];
        assert!(balanced_gap(&mut items, along_x, 0.0).is_none());
    }
}
