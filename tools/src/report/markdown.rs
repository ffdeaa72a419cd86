//! `report.md`: what was run, the figures of every method, the paper's beside them, the
//! figures, and what the simulation models and leaves out.

use super::{FIGURES, MAIN_METHODS};
use crate::experiment::{DayResult, Experiment, Trained};
use std::fmt::Write;
use wivi_localizer::evaluation::Evaluation;
use wivi_localizer::features::{Padding, Standardize};
use wivi_localizer::metrics::PaperMethod;
use wivi_localizer::settings::calibration::{Calibration, NEAR_M};
use wivi_localizer::train::association::held_out;
use wivi_localizer::train::{LrSchedule, Recipe, Selection, TrainSettings};

fn m2(v: f64) -> String {
    format!("{v:.2}")
}

fn pct(v: f64) -> String {
    format!("{:.0}%", 100.0 * v)
}

fn opt(v: Option<f64>, f: fn(f64) -> String) -> String {
    v.map_or("–".to_string(), f)
}

/// The table of every method × figure, in evaluation order.
fn methods_table(e: &Evaluation) -> String {
    let mut s = String::from(
        "| method | RMSE | MAE | STD | mean | median | p90 | max | ≤1 m | ≤2 m | ≤3 m |\n\
         |---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for m in &e.methods {
        let f = &m.summary;
        let _ = writeln!(
            s,
            "| `{}` | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            m.name,
            m2(f.rmse_m),
            m2(f.mae_m),
            m2(f.std_m),
            m2(f.mean_m),
            m2(f.median_m),
            m2(f.p90_m),
            m2(f.max_m),
            pct(f.under_1m),
            pct(f.under_2m),
            pct(f.under_3m)
        );
    }
    s
}

/// The paper's figures beside wivi's for the methods the paper reports.
fn paper_table(r: &DayResult) -> String {
    let metrics = &r.outcome.metrics;
    let paper = &metrics.paper;
    let none = PaperMethod::default();
    let mut s = format!(
        "| method | paper RMSE, one trajectory | paper RMSE / MAE / STD, {} points | paper ≤2 m | paper max | wivi RMSE | wivi MAE | wivi STD | wivi ≤2 m | wivi max |\n\
         |---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
        paper.comparison_n_test
    );
    for name in MAIN_METHODS {
        let t = paper.trajectory.get(name).unwrap_or(&none);
        let c = paper.comparison.get(name).unwrap_or(&none);
        let three = if c.rmse_m.is_some() {
            format!(
                "{} / {} / {}",
                opt(c.rmse_m, m2),
                opt(c.mae_m, m2),
                opt(c.std_m, m2)
            )
        } else {
            "–".to_string()
        };
        let Some(w) = metrics.methods.get(name) else {
            continue;
        };
        let _ = writeln!(
            s,
            "| `{name}` | {} | {three} | {} | {} | {} | {} | {} | {} | {} |",
            opt(t.rmse_m, m2),
            opt(t.under_2m, |v| format!("about {}", pct(v))),
            opt(t.max_m, |v| format!("about {v:.0}")),
            m2(w.rmse_m),
            m2(w.mae_m),
            m2(w.std_m),
            pct(w.under_2m),
            m2(w.max_m)
        );
    }
    s
}

/// What the simulation models and what it leaves out (the radio's and camera's READMEs).
const SIMULATION: &str = "\
## What the simulation models, and what it leaves out

wivi reproduces the paper's experiment, not its numbers: nothing in the simulation or the
localizer was tuned to come near the paper's figures, which come from a real TIAGo++ robot in
a real building.

Modelled:

- **The floor** (the scene file): walls by material, doors (open or closed leaves), windows,
  glass doors, furniture, posters and signs, as one rapier world that the robot, the radio and
  the camera all use.
- **The robot**: a TIAGo-like differential-drive base (0.54 m across, 1 m/s, turns in place)
  that cannot pass through walls or furniture, driven along planned paths; its ground-truth
  pose (the paper's LiDAR SLAM) is the simulator's with a few centimetres and a degree of
  Gaussian noise.
- **WiFi** per logical AP and scan: log-distance path loss from the Friis loss at 1 m, the
  COST 231 multi-wall loss of every wall, door and piece of furniture the direct ray crosses,
  spatially correlated shadowing (Gudmundson: a static field and one drawn afresh each day),
  Rician (line of sight) or Rayleigh fading averaged over the 20 MHz band and correlated in
  time, slow drift of each AP over hours and days, people and the robot's body in the ray, and
  the card: 1 dB rounding, sensitivity, missed readings. The changes between days (APs removed,
  moved, replaced with new BSSIDs, re-powered; furniture moved; posters replaced) are scenario
  data.
- **The camera**: TIAGo's head camera (1.25 m, 60° field of view) rendered with wgpu (Vulkan,
  lavapipe on a CPU), supersampled and box-filtered to 58 × 58: procedural textures, furniture,
  door signs, posters, walking people as simple figures, ceiling lights and daylight from the
  windows, glass that shows the outside by day and reflects the room at night.

Left out:

- **Radio**: one direct ray per link. No reflection, diffraction or multipath geometry beyond
  the statistical fading; no signal leaking round corners or along corridors (APs two concrete
  walls away go unheard); the line-of-sight K-factor applies at every distance; the fading
  depends on time, not on the robot's position; sessions on the same day share that day's
  shadowing.
- **Camera**: simple lighting, baked per vertex (no shadows, no light passing from room to
  room, one bounce factor instead of global illumination); no motion blur, lens distortion,
  auto exposure or white balance; no sensor noise unless the scenario asks for it; people are
  simple figures; look-alike rooms are exactly alike apart from their signs and posters.
- **Robot**: no odometry drift, wheel slip or localization failure; the pose noise is
  independent from record to record.
";

/// "What this run shows": plain sentences computed from the figures, nothing interpreted
/// beyond them: the best method, the paper's claims about its four methods checked one by
/// one on the main day, and how the main methods changed from the first test day to the main
/// one.
fn findings(results: &[DayResult], main: usize) -> String {
    let r = &results[main];
    let e = &r.outcome.evaluation;
    let rmse = |d: &DayResult, name: &str| d.outcome.metrics.methods.get(name).map(|m| m.rmse_m);
    let mut s = String::from(
        "## What this run shows

",
    );
    let mut ranked: Vec<(&str, f64)> = e
        .methods
        .iter()
        .map(|m| (m.name.as_str(), m.summary.rmse_m))
        .filter(|(_, v)| v.is_finite())
        .collect();
    ranked.sort_by(|a, b| a.1.total_cmp(&b.1));
    if let Some((best, v)) = ranked.first() {
        let place = ranked.iter().position(|(n, _)| *n == "double_layer");
        let _ = write!(
            s,
            "- On day \"{}\" the lowest RMSE of the {} methods is `{best}`'s, {v:.2} m",
            r.day,
            ranked.len()
        );
        match place {
            Some(i) if ranked[i].0 != *best => {
                let _ = writeln!(
                    s,
                    "; `double_layer` comes {} with {:.2} m.",
                    ordinal(i + 1),
                    ranked[i].1
                );
            }
            _ => s.push_str(".\n"),
        }
    }
    // The paper's claims: double layer below each of the other three (its trajectory figure).
    let paper = |name: &str| {
        r.outcome
            .metrics
            .paper
            .trajectory
            .get(name)
            .and_then(|m| m.rmse_m)
    };
    for other in ["wifi", "visual", "first_layer"] {
        if let (Some(d), Some(o)) = (rmse(r, "double_layer"), rmse(r, other)) {
            let claim = match (paper("double_layer"), paper(other)) {
                (Some(pd), Some(po)) => format!(" ({pd:.2} m against {po:.2} m on its trajectory)"),
                _ => String::new(),
            };
            let _ = writeln!(
                s,
                "- The paper's double layer beats {other} alone{claim}; here it {}: {d:.2} m \
                 against {o:.2} m.",
                if d < o { "does" } else { "does not" }
            );
        }
    }
    // What the photos allow without learning, per day: f_v against the pixel match.
    for d in results {
        if let (Some(v), Some(nn)) = (rmse(d, "visual"), rmse(d, "visual_nn")) {
            let _ = writeln!(
                s,
                "- On day \"{}\" the visual network `visual` ({v:.2} m) {} the raw-pixel \
                 nearest neighbour `visual_nn` ({nn:.2} m).",
                d.day,
                if v <= nn {
                    "matches or beats"
                } else {
                    "loses to"
                }
            );
        }
    }
    if results.len() > 1 && main != 0 {
        let first = &results[0];
        let mut parts = Vec::new();
        for name in ["wifi", "visual", "double_layer", "knn_scans", "visual_nn"] {
            if let (Some(a), Some(b)) = (rmse(first, name), rmse(r, name)) {
                parts.push(format!("`{name}` {a:.2} → {b:.2} m"));
            }
        }
        if !parts.is_empty() {
            let _ = writeln!(
                s,
                "- From day \"{}\" to day \"{}\" the RMSE went: {}.",
                first.day,
                r.day,
                parts.join(", ")
            );
        }
    }
    s.push('\n');
    s
}

fn ordinal(n: usize) -> String {
    let suffix = match (n % 10, n % 100) {
        (1, 11) | (2, 12) | (3, 13) => "th",
        (1, _) => "st",
        (2, _) => "nd",
        (3, _) => "rd",
        _ => "th",
    };
    format!("{n}{suffix}")
}

/// What the training row says of the networks' ensembles: nothing for single networks, else
/// "; p_w the mean of N f_w networks and p_v the mean of M f_v networks, each …", either
/// part alone where only one network has members (a WiFi-only model has no `f_v`), and
/// whether the members hold out their own folds.
fn ensembles(st: &TrainSettings, has_photos: bool) -> String {
    let mut means = Vec::new();
    if st.wifi_members > 1 {
        means.push(format!("p_w the mean of {} f_w networks", st.wifi_members));
    }
    if has_photos && st.visual_members > 1 {
        means.push(format!(
            "p_v the mean of {} f_v networks",
            st.visual_members
        ));
    }
    if means.is_empty() {
        return String::new();
    }
    let folds = if st.member_folds {
        " and, past the first, its own held-out fold"
    } else {
        ""
    };
    format!(
        "; {}, each from its own initialization, shuffles and perturbations{folds} (a deep \
         ensemble, Lakshminarayanan et al., NeurIPS 2017)",
        means.join(" and ")
    )
}

/// A network's temperature, top-1 ECE and ECE within [`NEAR_M`] as the report's table shows
/// them: "1 (not calibrated)" and dashes without calibration, a dash for the ECE within
/// [`NEAR_M`] of a model from before it.
fn calibration_cells(c: Option<Calibration>) -> (String, String, String) {
    let before_after = |b: f64, a: f64| format!("{b:.3} → {a:.3}");
    c.map_or(
        (
            "1 (not calibrated)".to_string(),
            "–".to_string(),
            "–".to_string(),
        ),
        |c| {
            (
                format!("{:.2}", c.temperature),
                before_after(c.ece_before, c.ece_after),
                c.near_ece_before
                    .zip(c.near_ece_after)
                    .map_or("–".to_string(), |(b, a)| before_after(b, a)),
            )
        },
    )
}

/// The training rows of the report's summary table: the recipe and what it did.
fn training_rows(
    st: &TrainSettings,
    pairs: usize,
    all_pairs: usize,
    wifi_groups: usize,
    photo_groups: usize,
) -> String {
    let selection = match (st.val_fraction > 0.0, st.selection) {
        (false, _) | (true, Selection::Last) => "the last epoch kept".to_string(),
        (true, Selection::ValLoss) => format!(
            "the epoch of the smallest validation loss kept, stopping after {} epochs without a better one",
            st.patience
        ),
        (true, Selection::ValError) => format!(
            "the epoch of the smallest validation error (metres) kept, stopping after {} epochs without a better one",
            st.patience
        ),
    };
    let selection = match st.average_epochs {
        0 | 1 => selection,
        n if st.val_fraction > 0.0 && st.selection != Selection::Last => format!(
            "{selection}, or the mean of the last {n} epochs' weights where it validates better \
             (stochastic weight averaging, Izmailov et al., UAI 2018)"
        ),
        n => format!(
            "the mean of the last {n} epochs' weights kept (stochastic weight averaging, \
             Izmailov et al., UAI 2018)"
        ),
    };
    let w = &st.wifi_augment;
    let p = &st.photo_augment;
    let wifi = if w.is_active() {
        let moved = if w.ap_move_max > 0.0 {
            format!(
                ", up to {:.0}% moved (reading what they read at a surveyed point up to {} m away)",
                100.0 * w.ap_move_max,
                w.ap_move_m
            )
        } else {
            String::new()
        };
        format!(
            "up to {:.0}% of the APs vanish{moved}, per-AP offsets σ {} dB, reading noise σ {} dB, {:.0}% of readings missed",
            100.0 * w.ap_vanish_max, w.ap_offset_db, w.scan_noise_db, 100.0 * w.missed_reading
        )
    } else {
        "none".into()
    };
    let photo = if p.is_active() {
        format!(
            "exposure σ {} stops, white balance σ {} stops, contrast σ {}, noise σ {}, shifts up to {} px, {:.0}% of photos with a person-sized patch, blur σ up to {} px, {:.0}% with a window-sized region darkened",
            p.exposure_stops, p.white_balance_stops, p.contrast, p.noise, p.shift_px, 100.0 * p.occlusion, p.blur_px, 100.0 * p.shade
        )
    } else {
        "none".into()
    };
    let targets = if st.label_spread_m > 0.0 {
        format!(
            "soft: each cell of the sample's floor a share ∝ exp(−d²/2σ²), σ = {} m (Díaz & Marathe, CVPR 2019); validation figures and the top-1 ECE are against the surveyed cell",
            st.label_spread_m
        )
    } else {
        "one-hot: the surveyed cell".into()
    };
    let ensemble = ensembles(st, photo_groups > 0);
    format!(
        "| training recipe | `{}` ({}) |\n\
         | training | at most {} epochs, {selection}; batch {}, AdamW {}{}; {pairs} (WiFi group, photo group) \
         pairs drawn per point of the {all_pairs} training pairs this survey has ({wifi_groups} × {photo_groups} groups, \
         after {:.0}% of each point's groups were held out for validation), where the paper trains on all 100 × 100 = 10,000 of its survey's{ensemble} |\n\
         | targets | {targets} |\n\
         | augmentation | WiFi: {wifi}; photos: {photo} |\n\
         | calibration | {} |\n\n",
        st.recipe,
        match st.recipe {
            Recipe::Paper => "the paper's training as written",
            Recipe::Robust => "wivi's default: augmentation, soft targets, validation, weight averaging, calibration",
        },
        st.epochs,
        st.batch_size,
        st.learning_rate,
        match st.lr_schedule {
            LrSchedule::Constant => "",
            LrSchedule::Cosine => " annealed to 0 over the epochs (cosine)",
        },
        100.0 * st.val_fraction,
        if st.calibrate && st.val_fraction > 0.0 {
            "each network's logits divided by a temperature T fitted on the held-out groups (Guo et al., ICML 2017), never below 1"
        } else {
            "none: the softmax as it comes (T = 1)"
        },
    )
}

/// The whole `report.md`.
pub fn report_md(
    exp: &Experiment,
    trained: &Trained,
    results: &[DayResult],
    main: usize,
) -> String {
    let sc = &exp.scenario;
    let r = &results[main];
    let e = &r.outcome.evaluation;
    let seed = sc.seeds.master;
    let mut s = format!("# wivi report: `{}`, seed {seed}\n\n", sc.file.name);
    if !sc.file.description.is_empty() {
        let _ = writeln!(s, "{}\n", sc.file.description);
    }
    let survey = &trained.survey;
    let scans = survey.records.first().map_or(0, |r| r.rssi.rows);
    let photos = survey
        .records
        .first()
        .and_then(|r| r.photos.as_ref())
        .map_or(0, |p| p.count);
    let t = &sc.file.test;
    let st = &exp.settings;
    let c = &trained.model.config;
    let _ = writeln!(
        s,
        "| | |\n|---|---|\n\
         | scenario | `{}` (seed {seed}) |\n\
         | survey | day \"{}\": {} points, {scans} scans and {photos} photos at each (the paper: 1000 and 100) |\n\
         | test | day \"{}\": {} localization requests along the route, M = {} scans and S = {} photos each |\n\
         | model | K = {} APs, N = {} cells, inputs {}×{}, features: {} standardization, {} padding |",
        sc.path.display(),
        sc.survey_day().name,
        survey.records.len(),
        r.day,
        e.n_test,
        t.scans_per_request,
        t.photos_per_request,
        c.k,
        c.n_cells,
        c.input_side,
        c.input_side,
        match c.features.standardize {
            Standardize::PerQuery => "per-query",
            Standardize::Survey => "survey",
            Standardize::Pooled => "pooled",
        },
        match c.features.padding {
            Padding::ZeroRows => "zero-row",
            Padding::ZeroBeforeDft => "zero-before-DFT",
        },
    );
    // Training groups per point: the held-out ones are not paired for training.
    let train_groups = |n: usize| n - held_out(n, st.val_fraction);
    let wifi_groups = train_groups(scans / st.scans_per_query.max(1));
    let photo_groups = train_groups(photos / st.photos_per_query.max(1));
    let all_pairs = wifi_groups * photo_groups.max(1);
    let pairs = st.pairs_per_point.map_or(all_pairs, |p| p.min(all_pairs));
    s.push_str(&training_rows(
        st,
        pairs,
        all_pairs,
        wifi_groups,
        photo_groups,
    ));
    let _ = write!(
        s,
        "| network | epochs run | kept weights | training samples | validation accuracy | \
         validation error | temperature T | ECE before → after | ECE within {NEAR_M} m before → \
         after |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for n in &c.networks {
        let r = &n.result;
        let cal = calibration_cells(r.calibration);
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            n.name.member_name(n.member),
            r.epochs_run,
            r.kept(),
            r.train_samples,
            opt(r.val_accuracy, pct),
            opt(r.val_error_m, |v| format!("{v:.2} m")),
            cal.0,
            cal.1,
            cal.2
        );
    }
    let _ = writeln!(
        s,
        "\nValidation figures are on the survey's held-out groups (the last WiFi groups in time \
         and photo groups in angle of every point, perturbed as training samples are, with \
         draws fixed for the run); ECE is the expected calibration error over 15 confidence \
         bins of the top likelihood against the surveyed cell; ECE within {NEAR_M} m takes the \
         likelihood of the cells within {NEAR_M} m of the pick against whether the surveyed \
         cell is one of them, what soft targets train toward.",
    );
    let _ = writeln!(
        s,
        "\n## Every method on day \"{}\" ({} test points)\n\nErrors in metres; MAE is the paper's \
         L1 figure (mean of |x̂−x| + |ŷ−y|); shares are of test points.\n\n{}",
        r.day,
        e.n_test,
        methods_table(e)
    );
    let _ = writeln!(
        s,
        "## Beside the paper\n\nThe paper's figures (real TIAGo++ robot, test three months after the \
         survey; \"about\" where read off its figures) and wivi's on day \"{}\". The paper gives \
         RMSE, MAE and STD over its 98 test points for double layer only, and RMSE on one \
         trajectory for the four methods.\n\n{}",
        r.day,
        paper_table(r)
    );
    if results.len() > 1 {
        s.push_str("## Every test day (RMSE, m)\n\n| method |");
        for d in results {
            let _ = write!(s, " {} |", d.day);
        }
        s.push_str("\n|---|");
        s.push_str(&"---:|".repeat(results.len()));
        s.push('\n');
        for m in &e.methods {
            let _ = write!(s, "| `{}` |", m.name);
            for d in results {
                let v = d.outcome.metrics.methods.get(&m.name).map(|x| x.rmse_m);
                let _ = write!(s, " {} |", opt(v, m2));
            }
            s.push('\n');
        }
        s.push('\n');
    }
    s.push_str(&findings(results, main));
    s.push_str("## Figures\n\n");
    for (file, caption) in FIGURES {
        let _ = writeln!(s, "**{caption}** (`{file}`)\n\n![{caption}]({file})\n");
    }
    s.push_str(SIMULATION);
    s.push_str(
        "\n## Files\n\n- `metrics.json`: every method's figures and the paper's (schema: \
         `docs/metrics.md` in the wivi repository).\n- `estimates.json`: the truth and every \
         method's estimate at each test point.\n- the figures above.\n",
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_network_table_shows_both_calibration_errors_and_dashes_where_a_model_has_none() {
        let c = Calibration {
            temperature: 1.0,
            samples: 2500,
            nll_before: 0.7,
            nll_after: 0.7,
            ece_before: 0.3956,
            ece_after: 0.3956,
            near_ece_before: Some(0.0321),
            near_ece_after: Some(0.0321),
        };
        let cells = |t: &str, a: &str, b: &str| (t.to_string(), a.to_string(), b.to_string());
        assert_eq!(
            calibration_cells(Some(c)),
            cells("1.00", "0.396 → 0.396", "0.032 → 0.032")
        );
        let old = Calibration {
            temperature: 2.5,
            near_ece_before: None,
            near_ece_after: None,
            ..c
        };
        assert_eq!(
            calibration_cells(Some(old)),
            cells("2.50", "0.396 → 0.396", "–")
        );
        assert_eq!(
            calibration_cells(None),
            cells("1 (not calibrated)", "–", "–")
        );
    }

    #[test]
    fn the_augmentation_row_says_how_far_aps_move_only_when_they_do() {
        let mut st = TrainSettings::default();
        st.wifi_augment.ap_move_max = 0.0;
        let still = training_rows(&st, 100, 400, 80, 20);
        assert!(
            still.contains("up to 50% of the APs vanish, per-AP"),
            "{still}"
        );
        assert!(!still.contains("moved"), "{still}");
        st.wifi_augment.ap_move_max = 0.3;
        st.wifi_augment.ap_move_m = 10.0;
        let moving = training_rows(&st, 100, 400, 80, 20);
        assert!(
            moving.contains(
                "up to 50% of the APs vanish, up to 30% moved (reading what they read at a \
                 surveyed point up to 10 m away), per-AP"
            ),
            "{moving}"
        );
    }

    #[test]
    fn the_training_row_names_each_ensemble_and_a_wifi_only_model_has_no_f_v() {
        let mut st = TrainSettings::default();
        assert_eq!((st.wifi_members, st.visual_members), (2, 2));
        let robust = ensembles(&st, true);
        assert!(
            robust.starts_with(
                "; p_w the mean of 2 f_w networks and p_v the mean of 2 f_v networks, each \
                 from its own initialization"
            ),
            "{robust}"
        );
        assert_eq!(robust.matches("deep ensemble").count(), 1, "{robust}");
        assert!(!ensembles(&st, false).contains("f_v"));
        st.wifi_members = 1;
        let one_f_w = ensembles(&st, true);
        assert!(
            one_f_w.starts_with("; p_v the mean of 2 f_v networks"),
            "{one_f_w}"
        );
        assert!(!one_f_w.contains("p_w"), "{one_f_w}");
        assert_eq!(ensembles(&st, false), "");
        st.wifi_members = 3;
        let both = ensembles(&st, true);
        assert!(
            both.starts_with("; p_w the mean of 3 f_w networks and p_v the mean of 2 f_v"),
            "{both}"
        );
        assert!(!ensembles(&st, false).contains("f_v"));
        assert!(!both.contains("fold"), "{both}");
        st.member_folds = true;
        let folds = ensembles(&st, true);
        assert!(
            folds.contains("perturbations and, past the first, its own held-out fold (a deep"),
            "{folds}"
        );
    }
}
