//! Likelihood maps on `scenarios/quick.toml` as a user makes them: `wivi run --quick` stores
//! probability vectors over the model's cells whose `final` picks `double_layer`'s cell,
//! `wivi explain` draws one query's maps, the report adds maps of the worst and of random
//! test points, and bad runs, days, queries and likelihood files get one sentence each.

mod cli;

use cli::{one_line_error, succeed, wivi};
use std::fs;
use std::path::{Path, PathBuf};
use wivi_localizer::evaluation::{EstimatesFile, LikelihoodsFile, VECTORS};
use wivi_localizer::fusion::argmax;
use wivi_localizer::model::ModelConfig;

/// The quick run the command-line tests share.
fn quick_run() -> &'static Path {
    &cli::quick_run().dir
}

fn read_json<T: serde::de::DeserializeOwned>(path: &Path) -> T {
    serde_json::from_slice(&fs::read(path).unwrap())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// `wivi explain --run RUN --day DAY --query QUERY --out OUT`.
fn explain_cmd(run: &Path, day: &str, query: &str, out: &Path) -> std::process::Command {
    let mut c = wivi();
    c.args(["explain", "--run"])
        .arg(run)
        .args(["--day", day, "--query", query, "--out"])
        .arg(out);
    c
}

fn explain(run: &Path, day: &str, query: &str, out: &Path) -> std::process::Output {
    explain_cmd(run, day, query, out).output().unwrap()
}

#[test]
fn the_stored_vectors_are_probabilities_over_the_models_cells_and_final_picks_double_layers_cell() {
    let run = quick_run();
    let model: ModelConfig = read_json(&run.join("model/model.json"));
    let res = run.join("results/day90");
    let l: LikelihoodsFile = read_json(&res.join("likelihoods.json"));
    let e: EstimatesFile = read_json(&res.join("estimates.json"));
    assert_eq!(l.schema, 1);
    assert_eq!(l.cells.len(), model.n_cells);
    for (c, m) in l.cells.iter().zip(&model.cells) {
        assert_eq!((c.x_m, c.y_m), (m.x_m, m.y_m));
    }
    assert_eq!(l.queries.len(), e.n_test);
    assert!(e.n_test >= 8, "{} queries", e.n_test);
    for (i, q) in l.queries.iter().enumerate() {
        assert_eq!(q.record, e.truth.record_id[i]);
        for name in VECTORS {
            let v = q
                .vector(name)
                .unwrap_or_else(|| panic!("query {i}: no {name}"));
            assert_eq!(v.len(), model.n_cells, "query {i}: {name}");
            assert!(v.iter().all(|p| p.is_finite() && *p >= 0.0), "{name}");
            let sum: f64 = v.iter().map(|&p| p as f64).sum();
            assert!((sum - 1.0).abs() < 1e-5, "query {i}: {name} sums to {sum}");
        }
        let cell = |m: &str| e.methods[m].cell[i];
        assert_eq!(argmax(q.final_.as_deref().unwrap()), cell("double_layer"));
        assert_eq!(argmax(q.p_wvm.as_deref().unwrap()), cell("hadamard"));
        assert_eq!(argmax(&q.p_w), cell("wifi"));
        assert_eq!(argmax(q.p_v.as_deref().unwrap()), cell("visual"));
        assert_eq!(argmax(q.p_wv.as_deref().unwrap()), cell("first_layer"));
    }
}

#[test]
fn wivi_explain_draws_a_query_and_two_queries_differ() {
    let run = quick_run();
    let tmp = tempfile::tempdir().unwrap();
    let (a, b, a2) = (
        tmp.path().join("a.png"),
        tmp.path().join("b.png"),
        tmp.path().join("a2.png"),
    );
    let out = succeed(&mut explain_cmd(run, "day90", "0", &a));
    assert_eq!(
        String::from_utf8_lossy(&out.stdout),
        format!("wrote {}\n", a.display())
    );
    succeed(&mut explain_cmd(run, "day90", "5", &b));
    succeed(&mut explain_cmd(run, "day90", "0", &a2));
    // Five panels and the legend, two a row, of the teaching building (60 × 30 m plus 1 m
    // around, at 15 px/m, with axes and captions), under the title.
    for p in [&a, &b] {
        let img = image::open(p).unwrap();
        assert_eq!((img.width(), img.height()), (1996, 1766), "{}", p.display());
    }
    let (ia, ib) = (
        image::open(&a).unwrap().to_rgb8(),
        image::open(&b).unwrap().to_rgb8(),
    );
    let differing = ia.pixels().zip(ib.pixels()).filter(|(x, y)| x != y).count();
    assert!(differing > 10_000, "only {differing} pixels differ");
    assert!(
        fs::read(&a).unwrap() == fs::read(&a2).unwrap(),
        "not deterministic"
    );
    // The colour scale's viridis is there: dark purple cells and the bar's yellow end.
    let has = |c: [u8; 3]| ia.pixels().any(|p| p.0 == c);
    assert!(has([0x44, 0x01, 0x54]) && has([0xfd, 0xe7, 0x25]));
}

#[test]
fn the_report_maps_the_worst_and_random_test_points_and_links_them() {
    let run = quick_run();
    let report = run.join("report");
    let md = fs::read_to_string(report.join("report.md")).unwrap();
    let section = &md[md.find("## Likelihood maps").expect("no maps section")..];
    let e: EstimatesFile = read_json(&run.join("results/day90/estimates.json"));
    let picks = wivi::explain::report_queries(&e);
    assert_eq!(picks.len(), 6);
    // The three worst of double_layer first.
    let dl = &e.methods["double_layer"].error_m;
    let mut sorted = dl.clone();
    sorted.sort_by(|a, b| b.total_cmp(a));
    for (k, (i, _)) in picks.iter().take(3).enumerate() {
        assert_eq!(dl[*i], sorted[k]);
    }
    for (i, _) in &picks {
        let file = wivi::report::maps::map_file("day90", *i);
        assert!(section.contains(&format!("[{file}]({file})")), "{section}");
        let img = image::open(report.join(&file)).unwrap();
        assert_eq!((img.width(), img.height()), (1996, 1766));
    }
    let maps = fs::read_dir(&report)
        .unwrap()
        .flatten()
        .filter(|f| f.file_name().to_string_lossy().starts_with("likelihoods_"))
        .count();
    assert_eq!(maps, 6);
}

/// A copy of what `wivi explain` reads of the quick run: results, scene copies, model.json.
fn copy_run(to: &Path) -> PathBuf {
    let run = quick_run();
    for dir in ["results/day90", "test/day90", "model"] {
        fs::create_dir_all(to.join(dir)).unwrap();
    }
    for f in [
        "results/day90/estimates.json",
        "results/day90/likelihoods.json",
        "results/day90/metrics.json",
        "test/day90/scene.toml",
        "test/day90/scenario.toml",
        "model/model.json",
    ] {
        fs::copy(run.join(f), to.join(f)).unwrap();
    }
    to.to_path_buf()
}

#[test]
fn bad_runs_days_queries_and_likelihood_files_get_one_sentence() {
    let tmp = tempfile::tempdir().unwrap();
    let png = tmp.path().join("maps.png");
    let sentence =
        |run: &Path, day: &str, query: &str| one_line_error(&explain(run, day, query, &png));
    // A directory that is no run, or none at all.
    let empty = tmp.path().join("empty");
    fs::create_dir(&empty).unwrap();
    let e = empty.display();
    assert_eq!(
        sentence(&empty, "day90", "0"),
        format!(
            "wivi: {e}: has no results/ directory, so no test day was evaluated there; run \
             `wivi run --out {e}` first"
        )
    );
    let line = sentence(&tmp.path().join("nowhere"), "day90", "0");
    assert!(line.ends_with("nowhere: is not a run directory (it does not exist or is a file)"));

    let run = copy_run(&tmp.path().join("run"));
    let results = run.join("results");
    let lp = results.join("day90/likelihoods.json");
    let ep = results.join("day90/estimates.json");
    let e: EstimatesFile = read_json(&ep);
    let n = e.n_test;
    assert_eq!(
        sentence(&run, "day91", "0"),
        format!(
            "wivi: {}: has no day \"day91\"; the days there are day90",
            results.display()
        )
    );
    assert_eq!(
        sentence(&run, "day90", &n.to_string()),
        format!(
            "wivi: --query {n} is out of range: day \"day90\" has {n} queries ({}: n_test), \
             numbered 0 to {}",
            ep.display(),
            n - 1
        )
    );
    // Likelihoods that do not go with the estimates or the model.
    let good: LikelihoodsFile = read_json(&lp);
    let with = |f: &dyn Fn(&mut LikelihoodsFile)| {
        let mut l = good.clone();
        f(&mut l);
        fs::write(&lp, serde_json::to_vec(&l).unwrap()).unwrap();
        sentence(&run, "day90", "0")
    };
    let l = lp.display();
    assert_eq!(
        with(&|l| {
            l.queries.pop();
        }),
        format!(
            "wivi: {l}: queries: has {} entries, and {}: n_test is {n}",
            n - 1,
            ep.display()
        )
    );
    assert_eq!(
        with(&|l| l.queries[1].record = 7),
        format!(
            "wivi: {l}: queries[1].record: is 7, and {}: truth.record_id[1] is 1",
            ep.display()
        )
    );
    let cells = good.cells.len();
    assert_eq!(
        with(&|l| {
            l.queries[2].p_v.as_mut().unwrap().pop();
        }),
        format!(
            "wivi: {l}: queries[2].p_v: has {} values for the {cells} cells",
            cells - 1
        )
    );
    // A final vector swapped for p_wv, whose argmax is another cell at some query.
    let line = with(&|l| {
        for q in &mut l.queries {
            q.final_ = q.p_v.clone();
        }
    });
    assert!(
        line.contains(": is largest at cell ")
            && line.contains(&format!("and {}: methods.double_layer.cell[", ep.display())),
        "{line}"
    );
    let mp = run.join("model/model.json");
    let model: ModelConfig = read_json(&mp);
    let c0 = &model.cells[0];
    assert_eq!(
        with(&|l| l.cells[0].x_m += 1.0),
        format!(
            "wivi: {l}: cells[0]: is at ({}, {}), and {}: cells[0] ({}) at ({}, {})",
            c0.x_m + 1.0,
            c0.y_m,
            mp.display(),
            c0.id,
            c0.x_m,
            c0.y_m
        )
    );
    let line = with(&|l| l.schema = 9);
    assert_eq!(
        line,
        format!("wivi: {l}: schema: is 9, this wivi reads schema 1")
    );
    // Truncated, then missing.
    let bytes = serde_json::to_vec(&good).unwrap();
    fs::write(&lp, &bytes[..bytes.len() / 2]).unwrap();
    let line = sentence(&run, "day90", "0");
    assert!(
        line.starts_with(&format!(
            "wivi: {l}: does not read as wivi's likelihoods (line 1: "
        )),
        "{line}"
    );
    fs::remove_file(&lp).unwrap();
    let line = sentence(&run, "day90", "0");
    assert!(
        line.starts_with(&format!(
            "wivi: {l}: is missing: day \"day90\" was evaluated"
        )),
        "{line}"
    );
    assert!(!png.exists(), "a map was written");
    // Restored, it draws.
    fs::write(&lp, &bytes).unwrap();
    succeed(&mut explain_cmd(&run, "day90", "0", &png));
    assert!(png.exists());
}

#[test]
fn a_wifi_only_likelihood_file_gets_its_one_panel_beside_the_legend() {
    let tmp = tempfile::tempdir().unwrap();
    let run = copy_run(&tmp.path().join("run"));
    let lp = run.join("results/day90/likelihoods.json");
    let mut l: LikelihoodsFile = read_json(&lp);
    for q in &mut l.queries {
        (q.p_v, q.p_wv, q.p_wvm, q.final_) = (None, None, None, None);
    }
    fs::write(&lp, serde_json::to_vec(&l).unwrap()).unwrap();
    let png = tmp.path().join("wifi.png");
    succeed(&mut explain_cmd(&run, "day90", "1", &png));
    // One row: p_w and the legend.
    let img = image::open(&png).unwrap();
    assert_eq!((img.width(), img.height()), (1996, 618));
}
