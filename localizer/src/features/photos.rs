//! Photos as network input: each RGB8 photo becomes three planes (R, G, B), scaled from
//! 0..255 to [0, 1] (plain scaling, no per-image standardization: the colour level of a place
//! is information, and the same scaling works for any photo).

use crate::dataset::Photos;

/// Writes photos `indices` of `photos` into `out` as `3·len(indices)` planes of
/// `height × width`, photo after photo, R, G, B, each value in [0, 1].
pub fn photo_planes(photos: &Photos, indices: &[usize], out: &mut [f32]) {
    let (w, h) = (photos.width as usize, photos.height as usize);
    let plane = w * h;
    assert_eq!(
        out.len(),
        3 * plane * indices.len(),
        "output is not 3S × H × W"
    );
    for (slot, &i) in indices.iter().enumerate() {
        let px = photos.photo(i);
        let dst = &mut out[3 * plane * slot..3 * plane * (slot + 1)];
        let (r, rest) = dst.split_at_mut(plane);
        let (g, b) = rest.split_at_mut(plane);
        for (p, rgb) in px.chunks_exact(3).enumerate() {
            r[p] = rgb[0] as f32 / 255.0;
            g[p] = rgb[1] as f32 / 255.0;
            b[p] = rgb[2] as f32 / 255.0;
        }
    }
}

/// Indices of the photos of group `group` out of a ring of `count` photos taken at equal
/// angle steps, for `per_query` photos spread evenly around: `g, g + count/S, g + 2·count/S…`
/// (the paper's 100 photos in 100 groups of 4 spaced 90° apart). `None` if the ring has fewer
/// than `per_query` photos or `group` ≥ count/S.
pub fn ring_group(count: usize, per_query: usize, group: usize) -> Option<Vec<usize>> {
    let stride = count.checked_div(per_query)?;
    (group < stride).then(|| (0..per_query).map(|i| group + i * stride).collect())
}

/// Sorts photo `indices` by camera heading counter-clockwise from `from_rad` (`yaw_rad[i]` of
/// photo i, taken in [from, from + 2π)): the photos of a group always enter the network in
/// the same angular order, whichever photo was taken first (a survey ring and a query start
/// at different headings). Stable for equal headings.
///
/// The order has a seam: a group whose first heading is just past `from` and one just
/// before it hold nearly the same views, one slot apart. Training settings put it where the
/// robot seldom faces ([`crate::train::TrainSettings::photo_order_from_deg`]).
pub fn canonical_order(indices: &mut [usize], yaw_rad: &[f64], from_rad: f64) {
    let key = |i: usize| {
        yaw_rad
            .get(i)
            .map_or(0.0, |y| (y - from_rad).rem_euclid(std::f64::consts::TAU))
    };
    indices.sort_by(|&a, &b| key(a).total_cmp(&key(b)));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ring_of_100_gives_25_groups_of_4_photos_90_degrees_apart() {
        assert_eq!(ring_group(100, 4, 0), Some(vec![0, 25, 50, 75]));
        assert_eq!(ring_group(100, 4, 24), Some(vec![24, 49, 74, 99]));
        assert_eq!(ring_group(100, 4, 25), None);
        assert_eq!(ring_group(4, 4, 0), Some(vec![0, 1, 2, 3]));
        assert_eq!(ring_group(3, 4, 0), None);
    }

    #[test]
    fn photos_are_ordered_by_heading_from_east() {
        // Taken at 200°, 290°, 20°, 110°: ordered 20°, 110°, 200°, 290°.
        let yaw: Vec<f64> = [200.0f64, 290.0, 20.0, 110.0]
            .iter()
            .map(|d| d.to_radians())
            .collect();
        let mut idx = vec![0, 1, 2, 3];
        canonical_order(&mut idx, &yaw, 0.0);
        assert_eq!(idx, vec![2, 3, 0, 1]);
        // From −45°: 290° (−70°) is before the seam, so it comes last.
        let mut idx = vec![0, 1, 2, 3];
        canonical_order(&mut idx, &yaw, (-45f64).to_radians());
        assert_eq!(idx, vec![2, 3, 0, 1]);
        let mut idx = vec![0, 1, 2, 3];
        canonical_order(&mut idx, &yaw, (-80f64).to_radians());
        assert_eq!(idx, vec![1, 2, 3, 0]);
        // Headings of 89.5° and 0.5° + 90° steps: from 0° one slot apart, from −45° aligned.
        let ring =
            |o: f64| -> Vec<f64> { (0..4).map(|k| (o + 90.0 * k as f64).to_radians()).collect() };
        let first = |o: f64, from: f64| {
            let mut idx = vec![0, 1, 2, 3];
            canonical_order(&mut idx, &ring(o), from.to_radians());
            ring(o)[idx[0]].to_degrees().rem_euclid(360.0).round()
        };
        assert_eq!((first(89.5, 0.0), first(0.5, 0.0)), (90.0, 1.0));
        assert_eq!((first(89.5, -45.0), first(0.5, -45.0)), (360.0, 1.0));
        // Negative headings wrap: −90° is 270°.
        let mut idx = vec![0, 1];
        canonical_order(&mut idx, &[-std::f64::consts::FRAC_PI_2, 0.1], 0.0);
        assert_eq!(idx, vec![1, 0]);
    }

    #[test]
    fn photos_become_rgb_planes_in_the_order_asked() {
        // Two 2×1 photos: photo 0 red and black, photo 1 white and mid-grey.
        let photos = Photos {
            count: 2,
            width: 2,
            height: 1,
            pixels: vec![255, 0, 0, 0, 0, 0, 255, 255, 255, 51, 51, 51],
        };
        let mut out = [f32::NAN; 12];
        photo_planes(&photos, &[1, 0], &mut out);
        assert_eq!(
            out,
            [1.0, 0.2, 1.0, 0.2, 1.0, 0.2, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        );
    }
}
