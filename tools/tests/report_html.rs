//! `report/report.html` in a real browser: Debian's Chromium, headless, driven over the
//! DevTools protocol on a pipe (`--remote-debugging-pipe`: JSON messages ending in NUL, the
//! browser reading file descriptor 3 and writing 4). A quick run's page loads from disk with
//! no console error and no request; a click on a column header sorts the table; a click on a
//! test point (a mouse event at its place on the screen) opens its detail view, which shows
//! that point's photos, its survey cell's, every method's estimate and its five likelihood
//! maps, each checked against the run's own files.

mod cli;

use serde_json::{json, Value};
use std::io::{BufRead, BufReader, Write};
use std::os::fd::AsRawFd;
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{channel, Receiver};
use std::time::{Duration, Instant};

/// How long one DevTools command or awaited event may take.
const WAIT: Duration = Duration::from_secs(60);
/// The browser window, in CSS pixels.
const VIEWPORT: (u32, u32) = (1400, 1000);

/// Fails the test, in one sentence, when there is no `chromium` to run.
fn require_chromium() {
    if Command::new("chromium")
        .arg("--version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_err()
    {
        panic!(
            "chromium is not installed: this test needs Debian's chromium package, which \
             scripts/setup-system.sh installs"
        );
    }
}

/// A headless Chromium on a fresh profile, killed when dropped (test passed or failed).
struct Browser {
    child: Child,
    to_browser: std::io::PipeWriter,
    from_browser: Receiver<Value>,
    next_id: u64,
    session: Option<String>,
    /// Every event received so far.
    events: Vec<Value>,
    _profile: tempfile::TempDir,
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Browser {
    /// Starts Chromium with the flags that keep it off the (closed) network, and attaches to
    /// its page.
    fn launch() -> Browser {
        require_chromium();
        let profile = tempfile::tempdir().unwrap();
        let (browser_reads, to_browser) = std::io::pipe().unwrap();
        let (from_browser, browser_writes) = std::io::pipe().unwrap();
        let (r, w) = (browser_reads.as_raw_fd(), browser_writes.as_raw_fd());
        let log = std::fs::File::create(profile.path().join("chromium.log")).unwrap();
        let mut cmd = Command::new("chromium");
        cmd.args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--remote-debugging-pipe",
            &format!("--window-size={},{}", VIEWPORT.0, VIEWPORT.1),
        ])
        .arg(format!(
            "--user-data-dir={}",
            profile.path().join("profile").display()
        ))
        .arg("about:blank")
        .stdin(Stdio::null())
        .stdout(log.try_clone().unwrap())
        .stderr(log);
        // SAFETY: between fork and exec only async-signal-safe calls (fcntl, dup2). The pipe
        // ends are first moved above 10 so that dup2 onto 3 and 4 cannot overwrite them.
        unsafe {
            cmd.pre_exec(move || {
                let r2 = libc::fcntl(r, libc::F_DUPFD_CLOEXEC, 10);
                let w2 = libc::fcntl(w, libc::F_DUPFD_CLOEXEC, 10);
                if r2 < 0 || w2 < 0 || libc::dup2(r2, 3) < 0 || libc::dup2(w2, 4) < 0 {
                    return Err(std::io::Error::last_os_error());
                }
                Ok(())
            });
        }
        let child = cmd.spawn().expect("cannot start chromium");
        drop(browser_reads);
        drop(browser_writes);
        let (tx, rx) = channel();
        std::thread::spawn(move || {
            let mut reader = BufReader::new(from_browser);
            let mut buf = Vec::new();
            while reader.read_until(0, &mut buf).is_ok_and(|n| n > 0) {
                if buf.last() == Some(&0) {
                    buf.pop();
                }
                if let Ok(v) = serde_json::from_slice::<Value>(&buf) {
                    if tx.send(v).is_err() {
                        return;
                    }
                }
                buf.clear();
            }
        });
        let mut b = Browser {
            child,
            to_browser,
            from_browser: rx,
            next_id: 0,
            session: None,
            events: Vec::new(),
            _profile: profile,
        };
        let targets = b.call("Target.getTargets", json!({}));
        let page = targets["targetInfos"]
            .as_array()
            .unwrap()
            .iter()
            .find(|t| t["type"] == "page")
            .unwrap_or_else(|| panic!("chromium shows no page: {targets}"))["targetId"]
            .clone();
        let attached = b.call(
            "Target.attachToTarget",
            json!({"targetId": page, "flatten": true}),
        );
        b.session = Some(attached["sessionId"].as_str().unwrap().to_string());
        for domain in ["Runtime", "Log", "Network", "Page"] {
            b.call(&format!("{domain}.enable"), json!({}));
        }
        b.call(
            "Emulation.setDeviceMetricsOverride",
            json!({"width": VIEWPORT.0, "height": VIEWPORT.1, "deviceScaleFactor": 1, "mobile": false}),
        );
        b
    }

    /// The next message, within [`WAIT`].
    fn receive(&mut self, what: &str) -> Value {
        match self.from_browser.recv_timeout(WAIT) {
            Ok(v) => v,
            Err(e) => {
                let log = std::fs::read_to_string(self._profile.path().join("chromium.log"))
                    .unwrap_or_default();
                panic!("chromium did not answer {what} ({e}); its log:\n{log}")
            }
        }
    }

    /// Sends `method` to the page (the browser before attaching) and returns its result.
    fn call(&mut self, method: &str, params: Value) -> Value {
        self.next_id += 1;
        let id = self.next_id;
        let mut msg = json!({"id": id, "method": method, "params": params});
        if let Some(s) = &self.session {
            msg["sessionId"] = json!(s);
        }
        let mut bytes = serde_json::to_vec(&msg).unwrap();
        bytes.push(0);
        self.to_browser.write_all(&bytes).unwrap();
        loop {
            let v = self.receive(method);
            if v["id"] == id {
                assert!(v.get("error").is_none(), "{method} failed: {v}");
                return v["result"].clone();
            }
            self.events.push(v);
        }
    }

    /// Waits for event `method` (returns at once if it came already).
    fn wait_event(&mut self, method: &str) -> Value {
        if let Some(e) = self.events.iter().find(|e| e["method"] == method) {
            return e.clone();
        }
        loop {
            let v = self.receive(method);
            self.events.push(v.clone());
            if v["method"] == method {
                return v;
            }
        }
    }

    /// Opens `page` from disk: its `file://` URL and the seconds from the request until the
    /// page was loaded, its script had run and the browser had drawn it.
    fn open(&mut self, page: &Path) -> (String, f64) {
        let url = format!("file://{}", page.canonicalize().unwrap().display());
        let t0 = Instant::now();
        self.call("Page.navigate", json!({"url": url}));
        self.wait_event("Page.loadEventFired");
        let drawn = self.call(
            "Runtime.evaluate",
            json!({
                "expression": "new Promise(r => requestAnimationFrame(() => requestAnimationFrame(() => r(document.body.getAttribute('data-ready')))))",
                "awaitPromise": true,
                "returnByValue": true,
            }),
        );
        let seconds = t0.elapsed().as_secs_f64();
        assert_eq!(
            drawn["result"]["value"], "1",
            "the page's script did not finish: {drawn}"
        );
        (url, seconds)
    }

    /// The value of the JavaScript expression `js` in the page.
    fn eval(&mut self, js: &str) -> Value {
        let r = self.call(
            "Runtime.evaluate",
            json!({"expression": js, "returnByValue": true}),
        );
        assert!(r.get("exceptionDetails").is_none(), "{js} threw: {r}");
        r["result"]["value"].clone()
    }

    /// A left click at `(x, y)` CSS pixels of the viewport, as the mouse makes it.
    fn click(&mut self, (x, y): (f64, f64)) {
        self.call(
            "Input.dispatchMouseEvent",
            json!({"type": "mouseMoved", "x": x, "y": y}),
        );
        for kind in ["mousePressed", "mouseReleased"] {
            self.call(
                "Input.dispatchMouseEvent",
                json!({"type": kind, "x": x, "y": y, "button": "left", "clickCount": 1}),
            );
        }
    }

    /// The centre, on the screen, of the element `selector` (scrolled into view first).
    fn centre(&mut self, selector: &str) -> (f64, f64) {
        let v = self.eval(&format!(
            "(() => {{ const e = document.querySelector({selector:?}); if (!e) return null; \
             e.scrollIntoView({{block: 'center'}}); const r = e.getBoundingClientRect(); \
             return [r.x + r.width / 2, r.y + r.height / 2]; }})()"
        ));
        assert!(!v.is_null(), "the page has no {selector}");
        (v[0].as_f64().unwrap(), v[1].as_f64().unwrap())
    }

    /// A PNG screenshot of the viewport, written to `path`.
    fn screenshot(&mut self, path: &Path) {
        let r = self.call("Page.captureScreenshot", json!({"format": "png"}));
        let png = base64_decode(r["data"].as_str().unwrap());
        std::fs::write(path, png).unwrap();
    }

    /// Console errors, exceptions, failed loads and requests for anything but the file
    /// itself and `data:` URIs, among the events so far.
    fn problems(&self, page_url: &str) -> Vec<String> {
        let mut out = Vec::new();
        for e in &self.events {
            let p = &e["params"];
            match e["method"].as_str().unwrap_or("") {
                "Runtime.exceptionThrown" => out.push(format!("exception: {p}")),
                "Runtime.consoleAPICalled"
                    if matches!(p["type"].as_str(), Some("error" | "assert")) =>
                {
                    out.push(format!("console error: {p}"))
                }
                "Log.entryAdded" if p["entry"]["level"] == "error" => {
                    out.push(format!("log error: {}", p["entry"]))
                }
                "Network.loadingFailed" => out.push(format!("failed load: {p}")),
                "Network.requestWillBeSent" => {
                    let url = p["request"]["url"].as_str().unwrap_or("");
                    if url != page_url && !url.starts_with("data:") {
                        out.push(format!("request: {url}"));
                    }
                }
                _ => {}
            }
        }
        out
    }
}

/// Standard base64 (RFC 4648) back to bytes.
fn base64_decode(text: &str) -> Vec<u8> {
    let value = |c: u8| match c {
        b'A'..=b'Z' => c - b'A',
        b'a'..=b'z' => c - b'a' + 26,
        b'0'..=b'9' => c - b'0' + 52,
        b'+' => 62,
        b'/' => 63,
        _ => panic!("not base64: {}", c as char),
    };
    let digits: Vec<u8> = text.bytes().filter(|&c| c != b'=').map(value).collect();
    let mut out = Vec::with_capacity(digits.len() * 3 / 4);
    for chunk in digits.chunks(4) {
        let n = chunk
            .iter()
            .enumerate()
            .fold(0u32, |n, (i, &d)| n | (d as u32) << (18 - 6 * i));
        for k in 0..chunk.len().saturating_sub(1) {
            out.push((n >> (16 - 8 * k)) as u8);
        }
    }
    out
}

/// The pixels of a PNG `data:` URI.
fn data_uri_pixels(uri: &str) -> image::RgbImage {
    let b64 = uri
        .strip_prefix("data:image/png;base64,")
        .unwrap_or_else(|| panic!("not a PNG data URI: {}", &uri[..uri.len().min(40)]));
    image::load_from_memory(&base64_decode(b64))
        .unwrap()
        .to_rgb8()
}

/// The photos of a dataset's record `id`: its strip cut into `count` images.
fn record_photos(dataset: &Path, id: usize) -> Vec<image::RgbImage> {
    let records: Value =
        serde_json::from_slice(&std::fs::read(dataset.join("records.json")).unwrap()).unwrap();
    let list = records
        .as_array()
        .or_else(|| records["records"].as_array())
        .unwrap();
    let rec = list.iter().find(|r| r["id"] == id).unwrap();
    let strip = image::open(dataset.join(rec["image_file"].as_str().unwrap()))
        .unwrap()
        .to_rgb8();
    let count = rec["photo_yaw_rad"].as_array().unwrap().len() as u32;
    let w = strip.width() / count;
    (0..count)
        .map(|k| image::imageops::crop_imm(&strip, k * w, 0, w, strip.height()).to_image())
        .collect()
}

/// The quick run the command-line tests share, with its report.
fn quick_run() -> PathBuf {
    cli::quick_run().dir.clone()
}

/// The main test day of the quick run.
const DAY: &str = "day90";

#[test]
fn the_report_page_opens_offline_sorts_and_shows_a_clicked_points_photos_and_likelihood_maps() {
    require_chromium();
    let run = quick_run();
    let page = run.join("report/report.html");
    let bytes = std::fs::read(&page).unwrap();
    let text = String::from_utf8(bytes).unwrap();
    for remote in [
        "src=\"http",
        "href=\"http",
        "src=\"//",
        "href=\"//",
        "url(",
        "@import",
    ] {
        assert!(
            !text.contains(remote),
            "report.html refers to something outside itself: {remote}"
        );
    }
    assert!(
        text.contains("content=\"default-src 'none';"),
        "no Content-Security-Policy"
    );
    let lk: Value = serde_json::from_slice(
        &std::fs::read(run.join("results").join(DAY).join("likelihoods.json")).unwrap(),
    )
    .unwrap();
    let estimates: Value =
        serde_json::from_slice(&std::fs::read(run.join("report/estimates.json")).unwrap()).unwrap();
    let n_methods = estimates["order"].as_array().unwrap().len();

    let mut b = Browser::launch();
    let (url, load_s) = b.open(&page);
    eprintln!("report.html ({} bytes) shown in {load_s:.2} s", text.len());
    let shots = Path::new(env!("CARGO_TARGET_TMPDIR"));
    b.screenshot(&shots.join("report-html-page.png"));

    // The table: one row per method; a click on RMSE sorts it ascending, a second descending.
    let rows = "[...document.querySelectorAll('#methods tbody tr')]";
    assert_eq!(b.eval(&format!("{rows}.length")), n_methods);
    let rmse_column = format!("{rows}.map(r => parseFloat(r.children[1].textContent))");
    let header = "#methods th[data-col=\"0\"]";
    for (want, order) in [("ascending", 1.0), ("descending", -1.0)] {
        let at = b.centre(header);
        b.click(at);
        let col = b.eval(&rmse_column);
        let v: Vec<f64> = col
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert!(
            v.windows(2).all(|w| order * (w[1] - w[0]) >= 0.0),
            "RMSE not {want}: {v:?}"
        );
        assert_eq!(
            b.eval(&format!(
                "document.querySelector('{}').getAttribute('aria-sort')",
                header.replace('\'', "\\'")
            )),
            want
        );
    }

    // A click on a test point, where it is drawn, opens its detail view.
    let n_test = estimates["n_test"].as_u64().unwrap() as usize;
    let k = n_test / 2;
    let dot = format!("#map .pt[data-point=\"{k}\"] .dot");
    let at = b.centre(&dot);
    let under = b.eval(&format!(
        "document.elementFromPoint({}, {}).closest('.pt')?.dataset.point",
        at.0, at.1
    ));
    assert_eq!(under, k.to_string(), "test point {k} is covered at {at:?}");
    assert_eq!(
        b.eval("document.getElementById('detail').hidden"),
        true,
        "the detail view is open before the click"
    );
    b.click(at);
    let detail = b.eval(
        "JSON.stringify({
          hidden: document.getElementById('detail').hidden,
          title: document.getElementById('detail-title').textContent,
          query: [...document.querySelectorAll('#detail .photos.query img')].map(i => [i.src, i.naturalWidth, i.getBoundingClientRect().width]),
          survey: [...document.querySelectorAll('#detail .photos.survey img')].map(i => [i.src, i.naturalWidth]),
          surveyTitle: [...document.querySelectorAll('#detail-photos h3')].map(h => h.textContent),
          methods: [...document.querySelectorAll('#detail-methods tbody tr')].map(r => r.dataset.method),
          maps: [...document.querySelectorAll('#lk-maps .lk-map')].map(f => ({
            vector: f.dataset.vector,
            values: [...f.querySelectorAll('rect[data-value]')].map(r => parseFloat(r.dataset.value)),
            fills: new Set([...f.querySelectorAll('rect[data-value]')].map(r => r.getAttribute('fill'))).size,
            width: f.getBoundingClientRect().width,
          })),
        })",
    );
    let d: Value = serde_json::from_str(detail.as_str().unwrap()).unwrap();
    b.screenshot(&shots.join("report-html-detail.png"));
    b.eval("document.getElementById('lk-maps').scrollIntoView()");
    b.screenshot(&shots.join("report-html-maps.png"));
    assert_eq!(d["hidden"], false, "the click did not open the detail view");
    let title = d["title"].as_str().unwrap();
    assert!(title.contains(&format!("Test point {}", k + 1)), "{title}");

    // Its photos are that query record's, pixel for pixel, drawn large enough to see.
    let record = estimates["truth"]["record_id"][k].as_u64().unwrap() as usize;
    let own = record_photos(&run.join("test").join(DAY), record);
    let shown = d["query"].as_array().unwrap();
    assert_eq!(shown.len(), own.len(), "{title}: query photos");
    for (s, want) in shown.iter().zip(&own) {
        assert_eq!(s[1], want.width(), "a query photo did not load");
        assert!(
            s[2].as_f64().unwrap() >= 100.0,
            "a query photo is drawn {s:?} px wide"
        );
        assert!(
            data_uri_pixels(s[0].as_str().unwrap()) == *want,
            "a query photo is not the record's"
        );
    }
    // The survey photos are photos of the nearest cell's survey record.
    let records: Value = serde_json::from_slice(
        &std::fs::read(run.join("test").join(DAY).join("records.json")).unwrap(),
    )
    .unwrap();
    let list = records
        .as_array()
        .or_else(|| records["records"].as_array())
        .unwrap();
    let cell = list.iter().find(|r| r["id"] == record).unwrap()["cell"]
        .as_u64()
        .unwrap() as usize;
    let manifest: Value = serde_json::from_slice(
        &std::fs::read(run.join("test").join(DAY).join("manifest.json")).unwrap(),
    )
    .unwrap();
    let cell_id = manifest["cells"][cell]["id"].as_str().unwrap();
    let survey_manifest: Value =
        serde_json::from_slice(&std::fs::read(run.join("survey/manifest.json")).unwrap()).unwrap();
    let survey_cell = survey_manifest["cells"]
        .as_array()
        .unwrap()
        .iter()
        .position(|c| c["id"] == cell_id)
        .unwrap();
    let survey_records: Value =
        serde_json::from_slice(&std::fs::read(run.join("survey/records.json")).unwrap()).unwrap();
    let survey_list = survey_records
        .as_array()
        .or_else(|| survey_records["records"].as_array())
        .unwrap();
    let survey_record = survey_list
        .iter()
        .find(|r| r["cell"] == survey_cell)
        .unwrap()["id"]
        .as_u64()
        .unwrap() as usize;
    let ring = record_photos(&run.join("survey"), survey_record);
    let theirs = d["survey"].as_array().unwrap();
    assert_eq!(theirs.len(), own.len(), "survey photos");
    for s in theirs {
        assert!(
            ring.contains(&data_uri_pixels(s[0].as_str().unwrap())),
            "a survey photo is not one of cell {cell_id}'s"
        );
    }
    assert!(
        d["surveyTitle"].to_string().contains(cell_id),
        "{}",
        d["surveyTitle"]
    );
    assert_eq!(d["methods"].as_array().unwrap().len(), n_methods);

    // Its five likelihood maps, one square per cell with the file's values, not one colour.
    let q = lk["queries"]
        .as_array()
        .unwrap()
        .iter()
        .find(|q| q["record"] == record)
        .unwrap();
    let maps = d["maps"].as_array().unwrap();
    let names: Vec<&str> = maps.iter().map(|m| m["vector"].as_str().unwrap()).collect();
    assert_eq!(names, ["p_w", "p_v", "p_wv", "p_wvm", "final"]);
    for m in maps {
        let name = m["vector"].as_str().unwrap();
        let want: Vec<f32> = serde_json::from_value(q[name].clone()).unwrap();
        let got: Vec<f32> = m["values"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap() as f32)
            .collect();
        assert_eq!(got, want, "{name}: the map's values are not the file's");
        assert!(
            m["fills"].as_u64().unwrap() > 1,
            "{name}: one colour for all"
        );
        assert!(m["width"].as_f64().unwrap() >= 300.0, "{name}: drawn {m}");
    }

    // Escape closes it; nothing went wrong on the way, and nothing was fetched.
    b.call(
        "Input.dispatchKeyEvent",
        json!({"type": "keyDown", "key": "Escape", "code": "Escape", "windowsVirtualKeyCode": 27}),
    );
    assert_eq!(b.eval("document.getElementById('detail').hidden"), true);
    let problems = b.problems(&url);
    assert!(problems.is_empty(), "{problems:#?}");
}

/// The figures of the issue for a finished run's page (the default run's, say): under 20 MB,
/// shown in Chromium in under 2 s, a test point's detail opening on a click. The page is
/// `WIVI_REPORT_HTML`; `cargo test --release -p wivi --test report_html -- --ignored
/// --nocapture` with it set prints the figures.
#[test]
#[ignore = "needs WIVI_REPORT_HTML, a finished run's report.html"]
fn a_finished_runs_page_is_under_20_mb_and_shows_in_under_2_s() {
    let page = PathBuf::from(
        std::env::var_os("WIVI_REPORT_HTML").expect("set WIVI_REPORT_HTML to a report.html"),
    );
    let size = std::fs::metadata(&page).unwrap().len();
    let mut b = Browser::launch();
    let (url, load_s) = b.open(&page);
    let at = b.centre("#map .pt[data-point=\"0\"] .dot");
    let t0 = Instant::now();
    b.click(at);
    let open = b.eval("!document.getElementById('detail').hidden");
    let detail_s = t0.elapsed().as_secs_f64();
    let shots = Path::new(env!("CARGO_TARGET_TMPDIR"));
    b.eval("document.getElementById('lk-maps').scrollIntoView()");
    b.screenshot(&shots.join("report-html-finished-maps.png"));
    eprintln!(
        "{}: {size} bytes ({:.1} MB), shown in {load_s:.2} s, a point's detail in {detail_s:.2} s",
        page.display(),
        size as f64 / 1e6
    );
    assert_eq!(open, true, "the click did not open the detail view");
    // Every test day's button shows that day's table and points.
    b.eval("document.getElementById('detail-close').click()");
    let days = b.eval("document.querySelectorAll('#days button').length");
    for day in 0..days.as_u64().unwrap() {
        let at = b.centre(&format!("#days button[data-day=\"{day}\"]"));
        b.click(at);
        let shown = b.eval(
            "[document.querySelector('#days button[aria-pressed=\"true\"]').textContent, \
             document.getElementById('table-title').textContent, \
             document.querySelectorAll('#map .pt').length]",
        );
        let name = shown[0]
            .as_str()
            .unwrap()
            .split('”')
            .next()
            .unwrap()
            .replace("day “", "");
        let title = shown[1].as_str().unwrap();
        assert!(
            title.contains(&format!("day “{name}” ({} test points)", shown[2])),
            "{shown}"
        );
    }
    let problems = b.problems(&url);
    assert!(problems.is_empty(), "{problems:#?}");
    assert!(size < 20_000_000, "{size} bytes");
    assert!(load_s < 2.0, "shown in {load_s:.2} s");
}
