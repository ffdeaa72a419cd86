//! `wivi`: the command line. Argument parsing and printing only; the work is in the libraries.

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// wivi: a simulation testbed for indoor robot localization from WiFi and camera data.
#[derive(Parser)]
#[command(name = "wivi", version, about, long_about = None)]
struct Cli {
    /// Threads for every parallel part (network kernels, input making, the camera's filter,
    /// lavapipe; candle's own pools run on one thread), given before the command: `wivi
    /// --threads 1 run` [default: WIVI_THREADS, else RAYON_NUM_THREADS, else every core].
    /// Results do not depend on it.
    #[arg(long)]
    threads: Option<usize>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Scene files: check one, draw its map.
    #[command(subcommand)]
    Scene(wivi::cmd::scene::SceneCmd),
    /// Scenario files: check one as recording would, without recording.
    #[command(subcommand)]
    Scenario(wivi::cmd::scenario::ScenarioCmd),
    /// Datasets: validate one and print a summary.
    #[command(subcommand)]
    Dataset(wivi::cmd::dataset::DatasetCmd),
    /// Record a scenario's survey day as a survey dataset (resumes an interrupted one).
    Survey(wivi::cmd::survey::SurveyArgs),
    /// Record a scenario's test run on one day as a query dataset (resumes an interrupted one).
    Collect(wivi::cmd::collect::CollectArgs),
    /// Camera views as PNG: one view, or a contact sheet of views from around the floor.
    Render(wivi::cmd::render::RenderArgs),
    /// The camera: the visual aliasing map (which survey points look alike).
    #[command(subcommand)]
    Camera(wivi::cmd::camera::CameraCmd),
    /// The WiFi radio: heat maps of an AP's mean RSSI, statistics of simulated scans.
    #[command(subcommand)]
    Radio(wivi::cmd::radio::RadioCmd),
    /// Benchmarks: speed figures for BENCHMARKS.md.
    #[command(subcommand)]
    Bench(wivi::cmd::bench::BenchCmd),
    /// Export a run or a dataset for other tools (MCAP for ROS 2).
    #[command(subcommand)]
    Export(wivi::cmd::export::ExportCmd),
    /// Import recorded data (the UJI long-term WiFi data, a ROS 2 bag) into the dataset format.
    #[command(subcommand)]
    Import(wivi::cmd::import::ImportCmd),
    /// Run every localization method on a query dataset: metrics.json and a table.
    Test(wivi::cmd::test::TestArgs),
    /// Likelihood maps of one query of a run: p_w, p_v, p_wv, their product and the final
    /// vector on the floor plan, with the truth and every method's estimate (PNG).
    Explain(wivi::cmd::explain::ExplainArgs),
    /// Train the localizer's networks (f_w, f_v, f_wv) on a survey dataset.
    // Boxed: its many recipe flags make it several times larger than any other command.
    Train(Box<wivi::cmd::train::TrainArgs>),
    /// The paper's experiment end to end: survey, training, test days, every method, report.
    Run(wivi::cmd::run::RunArgs),
    /// Robustness sweep: the methods after a share of the APs reconfigured, or one kind of
    /// change at a time (APs removed, moved, replaced, re-powered; light; people), over seeds.
    Sweep(wivi::cmd::sweep::SweepArgs),
}

fn main() -> ExitCode {
    // Before any thread exists.
    wivi::end_on_closed_stdout();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() {
                ExitCode::from(2)
            } else {
                ExitCode::SUCCESS
            };
        }
    };
    // `wivi bench train --threads N` is that benchmark's own setting, in place of the global one.
    let bench = match &cli.command {
        Command::Bench(c) => c.process_threads().filter(|&n| n > 0),
        _ => None,
    };
    let threads = bench.or(cli.threads);
    if threads == Some(0) {
        eprintln!("wivi: --threads must be at least 1");
        return ExitCode::from(2);
    }
    let n = threads.unwrap_or_else(wivi_localizer::threads::thread_count);
    // Candle's matrix products and element-wise ops run on one thread: at the LeNets' sizes
    // (fc1 is batch × 1936 × 120) its pools spent more time waking and spinning than
    // computing, and in training they took the cores from wivi's kernels and input maker
    // (training 1.2–1.4× faster, the same bytes: BENCHMARKS.md, "Stop 19"). `bench train`
    // keeps candle on every thread, as its stock-candle figures always were.
    let candle = if bench.is_some() { n } else { 1 };
    // Before any thread exists: every parallel part reads these when it starts.
    wivi::threads::set_threads(n, candle);
    let result = match cli.command {
        Command::Scene(c) => wivi::cmd::scene::run(c),
        Command::Scenario(c) => wivi::cmd::scenario::run(c),
        Command::Dataset(c) => wivi::cmd::dataset::run(c),
        Command::Survey(a) => wivi::cmd::survey::run(a),
        Command::Collect(a) => wivi::cmd::collect::run(a),
        Command::Render(a) => wivi::cmd::render::run(a),
        Command::Camera(c) => wivi::cmd::camera::run(c),
        Command::Radio(c) => wivi::cmd::radio::run(c),
        Command::Bench(c) => wivi::cmd::bench::run(c),
        Command::Export(c) => wivi::cmd::export::run(c),
        Command::Import(c) => wivi::cmd::import::run(c),
        Command::Test(a) => wivi::cmd::test::run(a),
        Command::Explain(a) => wivi::cmd::explain::run(a),
        Command::Train(a) => wivi::cmd::train::run(*a),
        Command::Run(a) => wivi::cmd::run::run(a),
        Command::Sweep(a) => wivi::cmd::sweep::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("wivi: {}", wivi::one_sentence(&e));
            ExitCode::FAILURE
        }
    }
}
