//! `prism compare`: the slides' GLSL peer, and `--all` as one table.

use super::*;

#[test]
fn compare_runs_the_slides_glsl_in_the_scenes_cube_map_mode() {
    let dir = temp_dir("compare-glsl");
    for (seamless, mode) in [("true", "seamless"), ("false", "clamped per face")] {
        let args = [
            "compare",
            &scene("fresnel"),
            "--backend",
            "glsl",
            "--size",
            "48x48",
            "--seamless",
            seamless,
            "--json",
            "report.json",
        ];
        let o = run_in(&dir, &args);
        assert_ok(&o);
        let out = stdout(&o);
        assert!(out.contains("backend glsl"), "{out}");
        assert!(out.contains(&format!("cube maps: CPU {mode}, GPU {mode}")), "{out}");
        let text = std::fs::read_to_string(dir.join("report.json")).unwrap();
        let json: serde_json::Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}: {text}"));
        assert_eq!(json["backend"], "glsl");
        assert_eq!(json["fill_rule"], "gl");
        assert_eq!(json["report"]["coverage"]["mismatches"], 0, "{text}");
    }
    let o = run_in(&dir, &["compare", "--backend", "metal"]);
    assert_fails(&o, "expected vulkan, gl or glsl");
}

/// `compare --all`: one Markdown table, a row per scene, peer and texture model with the peer's
/// interpolation and one with prism's, the peer's own texture model starred in two of them and
/// its interpolation in three wherever a peer draws a scene, and 0 coverage mismatches on the
/// wgpu peers; refusals are one line.
#[test]
fn compare_all_prints_every_scene_peer_and_model() {
    let dir = temp_dir("compare-all");
    let scenes = format!("{ROOT}/assets/scenes");
    let o = run_in(&dir, &["compare", "--all", &scenes, "--size", "16x16"]);
    assert_ok(&o);
    let out = stdout(&o);
    let rows: Vec<Vec<&str>> = out
        .lines()
        .skip(2)
        .map(|l| l.trim_matches('|').split('|').map(str::trim).collect())
        .collect();
    let scene_count = std::fs::read_dir(&scenes)
        .unwrap()
        .filter(|e| e.as_ref().unwrap().path().extension().is_some_and(|x| x == "toml"))
        .count();
    for peer in ["vulkan", "gl"] {
        let drawn: Vec<&Vec<&str>> = rows.iter().filter(|r| r[1] == peer).collect();
        assert_eq!(drawn.len(), 4 * scene_count, "{peer}: {out}");
        assert!(drawn.iter().all(|r| r[6] == "0"), "{peer}: coverage mismatches\n{out}");
        // Which of a row's three models are starred: texture, interpolation, vertex arithmetic.
        let starred = |r: &&Vec<&str>| {
            let m: Vec<&str> = r[2].split(" · ").collect();
            assert_eq!(m.len(), 3, "texture · interpolation · vertex: {}", r[2]);
            (m[0].ends_with('*'), m[1].ends_with('*'), m[2].ends_with('*'))
        };
        let count = |f: fn((bool, bool, bool)) -> bool| drawn.iter().filter(|r| f(starred(r))).count();
        assert_eq!(count(|s| s.0), 2 * scene_count, "{out}");
        assert_eq!(count(|s| s.1), 3 * scene_count, "{out}");
        assert_eq!(count(|s| s.0 && s.1), scene_count, "{out}");
        // Each peer's vertex arithmetic is modelled (lavapipe's, llvmpipe-GL's): starred in
        // the three model rows, not in the row of prism's own.
        assert_eq!(count(|s| s.2), 3 * scene_count, "{out}");
        let own = if peer == "vulkan" {
            "lavapipe *"
        } else {
            "llvmpipe-gl *"
        };
        assert!(
            drawn.iter().filter(|r| starred(r).2).all(|r| r[2].ends_with(own)),
            "{peer}: {out}"
        );
    }
    assert!(
        rows.iter()
            .any(|r| r[1] == "glsl" && r[2] == "mesa-float * · llvmpipe-last-vertex * · exact *"),
        "{out}"
    );
    let empty = temp_dir("compare-all-empty");
    let o = run_in(&dir, &["compare", "--all", empty.to_str().unwrap()]);
    assert_fails(&o, "no scene files (*.toml) to compare");
    let o = run_in(&dir, &["compare", "--all", &scenes, "--json", "x.json"]);
    assert_fails(&o, "--all prints one table");
    assert!(!dir.join("x.json").exists());
}

/// Loads `page` in headless Chromium (Debian's `chromium`, which the test script installs;
/// `PRISM_CHROMIUM` names another) and checks it: its console shows only the page's own "ready"
/// line, `ready` (so the script ran to its end, and nothing failed to load, decode or threw),
/// and its screenshot has at least `colours` colours (the images are drawn).
fn assert_chromium_draws(page: &Path, colours: usize, ready: &str) {
    let chromium = std::env::var("PRISM_CHROMIUM").unwrap_or_else(|_| "chromium".into());
    let shot = page.with_extension("png");
    let run = Command::new(&chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--enable-logging=stderr",
            "--v=0",
        ])
        .arg(format!("--screenshot={}", shot.display()))
        .args(["--window-size=1000,1200", &format!("file://{}", page.display())])
        .output()
        .unwrap_or_else(|e| {
            panic!("{chromium}: {e}: install Debian's chromium (scripts/test.sh does) or set PRISM_CHROMIUM")
        });
    let log = String::from_utf8_lossy(&run.stderr);
    let console: Vec<&str> = log.lines().filter(|l| l.contains(":CONSOLE")).collect();
    assert!(
        console.len() == 1 && console[0].contains(&format!("\"{ready}\"")),
        "{}: console messages (an error, or the script did not run): {console:?}",
        page.display()
    );
    let shot = image::open(&shot)
        .unwrap_or_else(|e| panic!("no screenshot: {e}\n{log}"))
        .to_rgb8();
    let seen: std::collections::HashSet<[u8; 3]> = shot.pixels().map(|p| p.0).collect();
    assert!(
        seen.len() > colours,
        "{}: {} colours: the images are not drawn",
        page.display(),
        seen.len()
    );
}

/// `compare --html`: one self-contained page with every image inlined, which Chromium loads
/// offline and draws without a console error.
#[test]
fn compare_html_is_one_page_that_chromium_loads_without_errors() {
    let dir = temp_dir("compare-html");
    let o = run_in(
        &dir,
        &[
            "compare",
            &scene("chromatic"),
            "--size",
            "64x64",
            "--explain",
            "2",
            // prism's own interpolation, so that there are pixels to explain (in the driver's
            // this small image is identical).
            "--interpolation",
            "exact",
            "--html",
            "report",
        ],
    );
    assert_ok(&o);
    let page = dir.join("report/index.html");
    let html = std::fs::read_to_string(&page).unwrap();
    assert_eq!(
        html.matches("src=\"data:image/png;base64,").count(),
        5,
        "cpu, peer, difference, FLIP, coverage"
    );
    assert!(
        !html.contains("http://") && !html.contains("https://"),
        "the page names a network address"
    );
    assert_eq!(
        html.matches("class=\"marker\"").count(),
        2 * 4,
        "the two explained pixels circled in the viewer and on each side-by-side image"
    );
    assert!(
        html.contains("<table class=\"figures\">") && html.contains("<th>PSNR</th>"),
        "the figures table"
    );
    assert_eq!(
        html.matches("<img data-copy=").count(),
        3,
        "CPU, peer and difference side by side"
    );
    assert_chromium_draws(&page, 500, "prism-report: ready, 3 side by side");
}

/// `trace --html`: the frame, the pixel enlarged and the trace on one page.
#[test]
fn trace_html_is_one_page_that_chromium_loads_without_errors() {
    let dir = temp_dir("trace-html");
    let o = run_in(&dir, &["trace", "--size", "64x64", "32", "30", "--html", "trace.html"]);
    assert_ok(&o);
    let page = dir.join("trace.html");
    let html = std::fs::read_to_string(&page).unwrap();
    assert_eq!(
        html.matches("src=\"data:image/png;base64,").count(),
        2,
        "the frame and the enlargement"
    );
    assert!(
        html.contains("fragment 1 of") && html.contains("pixel       image (32, 30)"),
        "the trace's text"
    );
    assert_chromium_draws(&page, 200, "prism-report: ready");
}
