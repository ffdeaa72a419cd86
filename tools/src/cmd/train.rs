//! `wivi train`: train the localizer's networks on a survey dataset and write a model.

use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use std::path::PathBuf;
use wivi_localizer::features::{FeatureSettings, Padding, Standardize, DEFAULT_FLOOR_DBM};
use wivi_localizer::out_dir::check_apart;
use wivi_localizer::settings::calibration::NEAR_M;
use wivi_localizer::train::{
    train_into, LrSchedule, Progress, Recipe, RecipeOverrides, Selection, TrainSettings,
    DEFAULT_MAX_APS, DEFAULT_PAIRS_PER_POINT, DEFAULT_PHOTOS_PER_QUERY, DEFAULT_SCANS_PER_QUERY,
};
use wivi_localizer::Dataset;

/// Where each AP's mean and deviation come from (see `wivi_localizer::features`).
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum StandardizeArg {
    /// Over the query's own M scans (keeps only each AP's fluctuation, not its level).
    PerQuery,
    /// Over the whole survey, stored in the model (keeps each AP's level).
    Survey,
    /// One mean and deviation for all APs, over the whole survey (keeps each AP's level in
    /// dB, as k-NN compares them).
    Pooled,
}

/// How the WiFi planes are made square when M ≠ K.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum PaddingArg {
    /// Spectrum of the M×K matrix, then S and S̃ padded with zero rows.
    ZeroRows,
    /// S padded with zero rows first, then the K×K spectrum.
    ZeroBeforeDft,
}

/// A training recipe (MODEL.md, "Recipes").
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum RecipeArg {
    /// Augmented WiFi and photos, a validation split, the epoch of the smallest validation
    /// error or the mean of the last epochs' weights, calibrated likelihoods.
    Robust,
    /// The paper's training: the survey as recorded, no validation, the last epoch.
    Paper,
}

/// Which epoch's weights are kept.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum SelectionArg {
    /// The smallest mean validation error distance, in metres.
    ValError,
    /// The smallest validation cross-entropy.
    ValLoss,
    /// The last epoch.
    Last,
}

/// How the learning rate changes after the warm-up.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum LrScheduleArg {
    /// It stays at its value.
    Constant,
    /// Cosine annealing to zero at the last epoch's end.
    Cosine,
}

/// Arguments of `wivi train`.
#[derive(Args, Debug)]
pub struct TrainArgs {
    /// The survey dataset directory.
    #[arg(long)]
    pub data: PathBuf,
    /// The model directory to write (must not hold a model; an interrupted run resumes).
    #[arg(long)]
    pub out: PathBuf,
    /// Train f_w only (WiFi-only datasets such as UJI's).
    #[arg(long)]
    pub wifi_only: bool,
    /// Most epochs per network (early stopping may end sooner).
    #[arg(long, default_value_t = TrainSettings::default().epochs)]
    pub epochs: usize,
    /// (WiFi group, photo group) pairs drawn per surveyed point, or `all`.
    #[arg(long, default_value_t = PairsArg(Some(DEFAULT_PAIRS_PER_POINT)), value_parser = parse_pairs)]
    pub pairs_per_point: PairsArg,
    /// Seed of the pair draw, shuffles and weight initialization.
    #[arg(long, default_value_t = TrainSettings::default().seed)]
    pub seed: u64,
    /// Samples per mini-batch.
    #[arg(long, default_value_t = TrainSettings::default().batch_size)]
    pub batch_size: usize,
    /// AdamW learning rate.
    #[arg(long, default_value_t = TrainSettings::default().learning_rate)]
    pub learning_rate: f64,
    /// AdamW weight decay.
    #[arg(long, default_value_t = TrainSettings::default().weight_decay)]
    pub weight_decay: f64,
    /// The training recipe; the flags below without a value take its settings.
    #[arg(long, value_enum, default_value_t = RecipeArg::Robust)]
    pub recipe: RecipeArg,
    /// Share of each point's WiFi and photo groups held out for validation [default: the
    /// recipe's: robust 0.2, paper 0].
    #[arg(long)]
    pub val_fraction: Option<f64>,
    /// Epochs without better validation figures before stopping.
    #[arg(long, default_value_t = TrainSettings::default().patience)]
    pub patience: usize,
    /// Epochs of linear learning-rate warm-up [default: robust 1, paper 0].
    #[arg(long)]
    pub warmup_epochs: Option<usize>,
    /// How the learning rate changes after the warm-up [default: constant in both recipes].
    #[arg(long, value_enum)]
    pub lr_schedule: Option<LrScheduleArg>,
    /// Which epoch's weights are kept [default: robust val-error, paper last].
    #[arg(long, value_enum)]
    pub selection: Option<SelectionArg>,
    /// Temperature-scale each network on the validation groups [default: robust true,
    /// paper false].
    #[arg(long)]
    pub calibrate: Option<bool>,
    /// Largest share of APs vanished from a training sample [default: robust 0.5, paper 0].
    #[arg(long)]
    pub ap_vanish_max: Option<f64>,
    /// σ of a training sample's per-AP offset, in dB [default: robust 3, paper 0].
    #[arg(long)]
    pub ap_offset_db: Option<f64>,
    /// σ of a training reading's noise, in dB [default: robust 2, paper 0].
    #[arg(long)]
    pub scan_noise_db: Option<f64>,
    /// Probability a training reading is missed [default: robust 0.05, paper 0].
    #[arg(long)]
    pub missed_reading: Option<f64>,
    /// Largest share of APs moved in a training sample: a moved AP's readings are its
    /// readings at another surveyed cell up to --ap-move-m away [default: robust 0.3, paper 0].
    #[arg(long)]
    pub ap_move_max: Option<f64>,
    /// Farthest a moved AP's readings are taken from, metres [default: robust 10, paper 0].
    #[arg(long)]
    pub ap_move_m: Option<f64>,
    /// σ of a training photo's exposure change, in stops [default: robust 0.3, paper 0].
    #[arg(long)]
    pub exposure_stops: Option<f64>,
    /// σ of a training photo's per-channel gain, in stops [default: robust 0.1, paper 0].
    #[arg(long)]
    pub white_balance_stops: Option<f64>,
    /// σ of a training photo's contrast factor [default: robust 0.1, paper 0].
    #[arg(long)]
    pub contrast: Option<f64>,
    /// σ of a training photo's pixel noise, full scale 1 [default: robust 0.02, paper 0].
    #[arg(long)]
    pub photo_noise: Option<f64>,
    /// Largest shift of a training photo, in pixels [default: robust 2, paper 0].
    #[arg(long)]
    pub shift_px: Option<usize>,
    /// Probability a training photo gets a person-sized flat patch [default: robust 0,
    /// paper 0].
    #[arg(long)]
    pub occlusion: Option<f64>,
    /// Largest Gaussian blur σ of a training photo, in pixels [default: robust 0, paper 0].
    #[arg(long)]
    pub blur_px: Option<f64>,
    /// Probability a training photo gets a window-sized region darkened (daylight gone at
    /// night) [default: robust 0, paper 0].
    #[arg(long)]
    pub shade: Option<f64>,
    /// Heading (degrees from the floor plan's x axis) from which a query's photos are put in
    /// order for the networks [default: robust -45, halfway between the axes; paper 0].
    #[arg(long, allow_hyphen_values = true)]
    pub photo_order_from_deg: Option<f64>,
    /// Spread of the training targets over the floor, metres: each cell of the sample's
    /// floor gets a share ∝ exp(-d²/2σ²) [default: robust 1, paper 0 (the surveyed cell only)].
    #[arg(long)]
    pub label_spread_m: Option<f64>,
    /// Largest displacement of the robot from its surveyed spot that a training photo is
    /// warped for, metres [default: robust 0, paper 0].
    #[arg(long)]
    pub viewpoint_m: Option<f64>,
    /// f_v networks trained, each from its own initialization, shuffles and perturbations,
    /// p_v the mean of theirs (an ensemble), 1–8 [default: robust 2, paper 1].
    #[arg(long)]
    pub visual_members: Option<usize>,
    /// f_w networks trained, each from its own initialization, shuffles and perturbations,
    /// p_w the mean of theirs (an ensemble), 1–8 [default: robust 2, paper 1].
    #[arg(long)]
    pub wifi_members: Option<usize>,
    /// Whether each ensemble member holds out its own validation fold (member i the i-th
    /// run of WiFi groups back from the last, the photo groups moved i steps round the ring),
    /// so that the members together train on more of the survey [default: robust false,
    /// paper false].
    #[arg(long)]
    pub member_folds: Option<bool>,
    /// Over how many of the last epochs each network's weights are averaged, the mean kept
    /// when it validates better than the best epoch (stochastic weight averaging; 0: none)
    /// [default: robust 4, paper 0].
    #[arg(long)]
    pub average_epochs: Option<usize>,
    /// M, RSSI scans per query.
    #[arg(long, default_value_t = DEFAULT_SCANS_PER_QUERY)]
    pub scans_per_query: usize,
    /// S, photos per query (spread evenly around).
    #[arg(long, default_value_t = DEFAULT_PHOTOS_PER_QUERY)]
    pub photos_per_query: usize,
    /// Most APs the model keeps (the most often heard beyond).
    #[arg(long, default_value_t = DEFAULT_MAX_APS)]
    pub max_aps: usize,
    /// Side of the network inputs in pixels [default: the photos' side; WiFi-only:
    /// max(M, K), at least 16].
    #[arg(long)]
    pub input_side: Option<usize>,
    /// RSSI given to an AP not heard in a scan, in dBm.
    #[arg(long, default_value_t = DEFAULT_FLOOR_DBM, allow_negative_numbers = true)]
    pub floor_dbm: f32,
    /// Where each AP's mean and deviation come from.
    #[arg(long, value_enum, default_value_t = StandardizeArg::Survey)]
    pub standardize: StandardizeArg,
    /// How S and its spectrum are made square.
    #[arg(long, value_enum, default_value_t = PaddingArg::ZeroRows)]
    pub padding: PaddingArg,
    /// CPU threads for the convolutions and input making, shared out among the networks
    /// that train side by side, one lane a thread [default: the global --threads, else
    /// WIVI_THREADS, else RAYON_NUM_THREADS, else every core]; the model is the same
    /// whatever the count.
    #[arg(long)]
    pub threads: Option<usize>,
}

/// A pair count or all pairs.
#[derive(Clone, Copy, Debug)]
pub struct PairsArg(pub Option<usize>);

impl std::fmt::Display for PairsArg {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.0 {
            Some(n) => write!(f, "{n}"),
            None => f.write_str("all"),
        }
    }
}

fn parse_pairs(s: &str) -> Result<PairsArg, String> {
    if s == "all" {
        return Ok(PairsArg(None));
    }
    match s.parse::<usize>() {
        Ok(n) if n > 0 => Ok(PairsArg(Some(n))),
        _ => Err(format!("expected a positive number or `all`, got `{s}`")),
    }
}

impl TrainArgs {
    /// The library's settings for these arguments: the recipe's, with every flag given.
    pub fn settings(&self) -> TrainSettings {
        let recipe = match self.recipe {
            RecipeArg::Robust => Recipe::Robust,
            RecipeArg::Paper => Recipe::Paper,
        };
        let mut s = TrainSettings {
            epochs: self.epochs,
            batch_size: self.batch_size,
            learning_rate: self.learning_rate,
            weight_decay: self.weight_decay,
            pairs_per_point: self.pairs_per_point.0,
            patience: self.patience,
            seed: self.seed,
            wifi_only: self.wifi_only,
            max_aps: self.max_aps,
            scans_per_query: self.scans_per_query,
            photos_per_query: self.photos_per_query,
            input_side: self.input_side,
            features: FeatureSettings {
                floor_dbm: self.floor_dbm,
                standardize: match self.standardize {
                    StandardizeArg::PerQuery => Standardize::PerQuery,
                    StandardizeArg::Survey => Standardize::Survey,
                    StandardizeArg::Pooled => Standardize::Pooled,
                },
                padding: match self.padding {
                    PaddingArg::ZeroRows => Padding::ZeroRows,
                    PaddingArg::ZeroBeforeDft => Padding::ZeroBeforeDft,
                },
            },
            threads: self.threads,
            ..TrainSettings::for_recipe(recipe)
        };
        RecipeOverrides {
            val_fraction: self.val_fraction,
            selection: self.selection.map(|sel| match sel {
                SelectionArg::ValError => Selection::ValError,
                SelectionArg::ValLoss => Selection::ValLoss,
                SelectionArg::Last => Selection::Last,
            }),
            calibrate: self.calibrate,
            warmup_epochs: self.warmup_epochs,
            lr_schedule: self.lr_schedule.map(|l| match l {
                LrScheduleArg::Constant => LrSchedule::Constant,
                LrScheduleArg::Cosine => LrSchedule::Cosine,
            }),
            ap_vanish_max: self.ap_vanish_max,
            ap_offset_db: self.ap_offset_db,
            scan_noise_db: self.scan_noise_db,
            missed_reading: self.missed_reading,
            ap_move_max: self.ap_move_max,
            ap_move_m: self.ap_move_m,
            exposure_stops: self.exposure_stops,
            white_balance_stops: self.white_balance_stops,
            contrast: self.contrast,
            photo_noise: self.photo_noise,
            shift_px: self.shift_px,
            occlusion: self.occlusion,
            blur_px: self.blur_px,
            shade: self.shade,
            photo_order_from_deg: self.photo_order_from_deg,
            viewpoint_m: self.viewpoint_m,
            label_spread_m: self.label_spread_m,
            visual_members: self.visual_members,
            wifi_members: self.wifi_members,
            member_folds: self.member_folds,
            average_epochs: self.average_epochs,
        }
        .apply(&mut s);
        s
    }
}

fn pct(x: f64) -> String {
    format!("{:5.1}%", 100.0 * x)
}

/// Prints one progress event.
fn print(p: &Progress) {
    match p {
        Progress::Start {
            net,
            member,
            train_samples,
            val_samples,
        } => println!(
            "{}: training on {train_samples} samples, validating on {val_samples}",
            net.member_name(*member)
        ),
        Progress::Epoch(e) => {
            let val = match (e.val_loss, e.val_accuracy, e.val_error_m) {
                (Some(l), Some(a), Some(m)) => {
                    format!("val loss {l:.4} acc {} error {m:.2} m", pct(a))
                }
                _ => "no validation".to_string(),
            };
            println!(
                "{} epoch {:>3}/{}: lr {:.1e} loss {:.4} acc {} | {val} | {:.0} samples/s ({:.1}% waiting for inputs){}",
                e.net.member_name(e.member),
                e.epoch,
                e.epochs,
                e.learning_rate,
                e.train_loss,
                pct(e.train_accuracy),
                e.samples_per_s,
                100.0 * e.input_share,
                if e.best { " *" } else { "" }
            );
        }
        Progress::Done {
            net,
            member,
            result,
            resumed,
        } => {
            let how = if *resumed {
                "taken from the interrupted run"
            } else {
                "done"
            };
            let mut val = result
                .val_accuracy
                .map_or("no validation".to_string(), |a| {
                    format!("val acc {}", pct(a))
                });
            if let Some(c) = result.calibration {
                val.push_str(&format!(
                    ", temperature {:.2} (ECE {:.3} → {:.3}",
                    c.temperature, c.ece_before, c.ece_after
                ));
                if let Some((b, a)) = c.near_ece_before.zip(c.near_ece_after) {
                    val.push_str(&format!("; within {NEAR_M} m {b:.3} → {a:.3}"));
                }
                val.push(')');
            }
            println!(
                "{} {how}: kept {} of {}, {val}",
                net.member_name(*member),
                result.kept(),
                result.epochs_run
            );
        }
    }
}

/// Runs `wivi train`.
pub fn run(args: TrainArgs) -> Result<()> {
    let settings = args.settings();
    if settings.threads == Some(0) {
        anyhow::bail!("--threads must be at least 1");
    }
    if let Err((field, msg)) = settings.check() {
        let flag = if field == "noise" {
            "photo-noise".to_string()
        } else {
            field.replace('_', "-")
        };
        anyhow::bail!("--{flag} {msg}");
    }
    check_apart(&args.out, &args.data, "the survey dataset").map_err(anyhow::Error::msg)?;
    let data = Dataset::read(&args.data)
        .with_context(|| format!("cannot train on {}", args.data.display()))?;
    println!("{}: {}", args.data.display(), data.summary());
    let model = train_into(&data, &args.data, &args.out, &settings, &mut print)
        .with_context(|| format!("training on {} failed", args.data.display()))?;
    let c = &model.config;
    println!(
        "model written to {}: {} network(s), K = {} APs (of {}), N = {} cells, inputs {}×{}, M = {}{}",
        args.out.display(),
        c.networks.len(),
        c.k,
        c.survey.k,
        c.n_cells,
        c.input_side,
        c.input_side,
        c.scans_per_query,
        c.photos_per_query
            .map_or(String::new(), |s| format!(", S = {s} photos"))
    );
    Ok(())
}
