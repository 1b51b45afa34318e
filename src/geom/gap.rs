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
    // (unevenness, axis, plane offset, index) of the most even gap so far, and the items'
    // order along its axis.
    let mut best: Option<(usize, usize, f64, usize)> = None;
    let mut best_order = Vec::new();
    let (mut order, mut lows, mut highs) = (Vec::new(), Vec::new(), Vec::new());
    let mut starts = vec![f64::INFINITY; n + 1];
    for axis in 0..3 {
        lows.clear();
        highs.clear();
        for item in items.iter() {
            let (lo, hi) = extent(item, axis);
            lows.push(lo);
            highs.push(hi);
        }
        order.clear();
        order.extend((0..n).map(|i| sort_key(0.5 * (lows[i] + highs[i]), i)));
        order.sort_unstable();
        for k in (0..n).rev() {
            starts[k] = starts[k + 1].min(lows[position(order[k])]);
        }
        let mut reach = f64::NEG_INFINITY;
        let mut improved = false;
        for k in 1..n {
            reach = reach.max(highs[position(order[k - 1])]);
            let unevenness = k.abs_diff(n - k);
            if starts[k] - reach >= clearance && best.is_none_or(|b| unevenness < b.0) {
                best = Some((unevenness, axis, (reach + starts[k]) / 2.0, k));
                improved = true;
            }
        }
        if improved {
            std::mem::swap(&mut best_order, &mut order);
        }
    }
    let (_, axis, at, index) = best?;
    let sorted: Vec<T> = best_order.iter().map(|&key| items[position(key)]).collect();
    items.copy_from_slice(&sorted);
    Some((Plane::new(DVec3::AXES[axis], -at)?, index))
}

/// A sort key ordering by `value`, then by position `i`: the value's bits made to sort
/// as unsigned integers in the order of [`f64::total_cmp`], above the position.
fn sort_key(value: f64, i: usize) -> u128 {
    let bits = value.to_bits();
    let ordered = if bits >> 63 == 1 {
        !bits
    } else {
        bits | 1 << 63
    };
    u128::from(ordered) << 32 | i as u128
}

/// The position a [`sort_key`] was made for.
fn position(key: u128) -> usize {
    (key & u128::from(u32::MAX)) as usize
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

    #[test]
    fn sort_keys_order_as_total_cmp_then_position() {
        let values = [-3.5, -0.0, 0.0, 1e-300, 2.0, -1e-300, f64::INFINITY, -7.0];
        let mut by_key: Vec<usize> = (0..values.len()).collect();
        by_key.sort_by_key(|&i| sort_key(values[i], i));
        let mut by_value: Vec<usize> = (0..values.len()).collect();
        by_value.sort_by(|&a, &b| values[a].total_cmp(&values[b]).then(a.cmp(&b)));
        assert_eq!(by_key, by_value);
        assert!(sort_key(1.0, 3) < sort_key(1.0, 4));
        assert_eq!(position(sort_key(-2.0, 77)), 77);
    }
}
