//! The hard-fusion baselines the paper compares with (section "Comparison with other data
//! fusion methods"): WiFi selects a set of candidate cells, the visual network picks the
//! most likely among them. Cells outside the set are excluded whatever the camera says: the
//! information loss the paper's soft fusion avoids.

use crate::dataset::Cell;
use crate::fusion::argmax;

/// Cell `i`'s centre.
fn centre(cells: &[Cell], i: usize) -> (f64, f64) {
    (cells[i].x_m, cells[i].y_m)
}

/// The candidate most likely under `p_v` (the first of equal ones, in candidate order).
/// `candidates` is not empty.
pub fn pick_visual(candidates: &[usize], p_v: &[f32]) -> usize {
    let mut best = candidates[0];
    for &c in &candidates[1..] {
        if p_v[c] > p_v[best] {
            best = c;
        }
    }
    best
}

/// Cells ordered by `p_w`, most likely first (equal ones by index).
pub fn by_wifi_likelihood(p_w: &[f32]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..p_w.len()).collect();
    order.sort_by(|&a, &b| p_w[b].total_cmp(&p_w[a]).then(a.cmp(&b)));
    order
}

/// Distance threshold d: the cells whose centre lies within `radius_m` of the WiFi estimate
/// (the centre of the cell maximizing `p_w`, itself always included), in index order.
pub fn within_radius_of_wifi(cells: &[Cell], p_w: &[f32], radius_m: f64) -> Vec<usize> {
    let Some(w) = argmax(p_w) else {
        return Vec::new();
    };
    let (wx, wy) = centre(cells, w);
    (0..cells.len())
        .filter(|&i| i == w || (cells[i].x_m - wx).hypot(cells[i].y_m - wy) <= radius_m)
        .collect()
}

/// Probability threshold γ: the smallest set of most WiFi-likely cells whose cumulative
/// `p_w` (normalized by its sum) reaches `gamma` (to within f32 rounding, a relative 10⁻⁶);
/// at least one cell. Most likely first.
pub fn wifi_probability_mass(p_w: &[f32], gamma: f64) -> Vec<usize> {
    let total: f64 = p_w.iter().map(|&p| p as f64).sum();
    let mut out = Vec::new();
    let mut cum = 0.0;
    for i in by_wifi_likelihood(p_w) {
        out.push(i);
        cum += p_w[i] as f64;
        if cum >= gamma * total * (1.0 - 1e-6) {
            break;
        }
    }
    out
}

/// Top-K: the `k` most WiFi-likely cells (all when there are fewer), most likely first.
pub fn wifi_top_k(p_w: &[f32], k: usize) -> Vec<usize> {
    let mut order = by_wifi_likelihood(p_w);
    order.truncate(k.max(1));
    order
}

/// Settings of wivi's reading of Tang's sequential fusion ([`tang_candidates`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TangSettings {
    /// Radius of the candidate disc in units of the WiFi spread σ_w.
    pub spread_factor: f64,
}

impl Default for TangSettings {
    /// 2σ_w: for an isotropic Gaussian WiFi error the disc holds 1 − e⁻⁴ ≈ 98 % of it (the top
    /// of the paper's γ range, 0.9..0.98).
    fn default() -> Self {
        TangSettings { spread_factor: 2.0 }
    }
}

/// Tang's sequential fusion, as wivi implements it. The paper describes it only as a recent
/// "hybrid data fusion criterion" in which WiFi gives a coarse position and images refine it
/// (Tang et al. use Gaussian process regression for the WiFi step). wivi's reading:
/// 1. WiFi coarse estimate: the `p_w`-weighted mean of the cell centres, μ_w (a regression
///    estimate, not a cell);
/// 2. its spread: σ_w = sqrt(Σ p_w,i ‖c_i − μ_w‖²), the RMS distance of the WiFi belief
///    from μ_w;
/// 3. candidates: the cells within `spread_factor`·σ_w of μ_w (a distance threshold whose
///    radius the WiFi probabilities set, hence "hybrid"), plus the cell nearest μ_w so the set
///    is never empty; in index order;
/// 4. the visual network picks among them ([`pick_visual`]).
pub fn tang_candidates(cells: &[Cell], p_w: &[f32], s: TangSettings) -> Vec<usize> {
    let total: f64 = p_w.iter().map(|&p| p as f64).sum();
    if cells.is_empty() || total <= 0.0 {
        return Vec::new();
    }
    let w = |i: usize| p_w[i] as f64 / total;
    let (mut mx, mut my) = (0.0, 0.0);
    for (i, c) in cells.iter().enumerate() {
        mx += w(i) * c.x_m;
        my += w(i) * c.y_m;
    }
    let dist = |i: usize| (cells[i].x_m - mx).hypot(cells[i].y_m - my);
    let spread = (0..cells.len())
        .map(|i| w(i) * dist(i).powi(2))
        .sum::<f64>()
        .sqrt();
    let radius = s.spread_factor * spread;
    let nearest = (0..cells.len())
        .min_by(|&a, &b| dist(a).total_cmp(&dist(b)))
        .unwrap_or(0);
    (0..cells.len())
        .filter(|&i| i == nearest || dist(i) <= radius)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Cells on a line, 1 m apart: x = 0, 1, 2, ...
    fn line(n: usize) -> Vec<Cell> {
        (0..n)
            .map(|i| Cell {
                id: format!("C{i}"),
                x_m: i as f64,
                y_m: 0.0,
                area: None,
            })
            .collect()
    }

    #[test]
    fn the_distance_threshold_keeps_cells_within_d_of_the_wifi_estimate() {
        let cells = line(10);
        let mut p_w = vec![0.01f32; 10];
        p_w[6] = 0.91;
        assert_eq!(
            within_radius_of_wifi(&cells, &p_w, 2.0),
            vec![4, 5, 6, 7, 8]
        );
        assert_eq!(within_radius_of_wifi(&cells, &p_w, 0.5), vec![6]);
        // The camera prefers cell 0 but it is out of the disc: cell 8 wins.
        let mut p_v = vec![0.0f32; 10];
        p_v[0] = 0.6;
        p_v[8] = 0.3;
        p_v[5] = 0.1;
        let c = within_radius_of_wifi(&cells, &p_w, 2.0);
        assert_eq!(pick_visual(&c, &p_v), 8);
    }

    #[test]
    fn the_probability_threshold_takes_the_smallest_set_reaching_gamma() {
        let p_w = [0.1f32, 0.5, 0.05, 0.3, 0.05];
        // 0.5 + 0.3 = 0.8 < 0.85 ≤ 0.8 + 0.1.
        assert_eq!(wifi_probability_mass(&p_w, 0.85), vec![1, 3, 0]);
        assert_eq!(wifi_probability_mass(&p_w, 0.8), vec![1, 3]);
        assert_eq!(wifi_probability_mass(&p_w, 0.1), vec![1]);
        assert_eq!(wifi_probability_mass(&p_w, 1.0).len(), 5);
    }

    #[test]
    fn top_k_takes_the_k_most_wifi_likely_cells() {
        let p_w = [0.1f32, 0.5, 0.05, 0.3, 0.05];
        assert_eq!(wifi_top_k(&p_w, 2), vec![1, 3]);
        // Ties by index.
        assert_eq!(wifi_top_k(&p_w, 5), vec![1, 3, 0, 2, 4]);
        assert_eq!(wifi_top_k(&p_w, 50).len(), 5);
    }

    #[test]
    fn tang_selects_a_disc_sized_by_the_wifi_spread() {
        let cells = line(11);
        // Belief split evenly between x = 4 and x = 6: μ = 5, σ = 1, disc of radius 2.
        let mut p_w = vec![0.0f32; 11];
        p_w[4] = 0.5;
        p_w[6] = 0.5;
        let s = TangSettings::default();
        assert_eq!(tang_candidates(&cells, &p_w, s), vec![3, 4, 5, 6, 7]);
        // A confident WiFi (σ = 0) leaves only the cell nearest μ.
        let mut sure = vec![0.0f32; 11];
        sure[2] = 1.0;
        assert_eq!(tang_candidates(&cells, &sure, s), vec![2]);
        // A wider belief widens the disc: 0 and 10 → μ = 5, σ = 5, radius 10: every cell.
        let mut wide = vec![0.0f32; 11];
        wide[0] = 0.5;
        wide[10] = 0.5;
        assert_eq!(tang_candidates(&cells, &wide, s).len(), 11);
    }
}
