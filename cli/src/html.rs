//! Self-contained HTML pages (every image inlined as a `data:` URL, the style and the script
//! inline: they open offline, from anywhere).
//!
//! - `prism compare --html DIR`: `DIR/index.html`, the CPU, peer and amplified difference images
//!   side by side, then in one viewer (toggle, swipe, or the difference), the worst pixels
//!   circled on each; the FLIP and
//!   coverage heatmaps; the report's figures as a table, then its text; and each worst pixel's
//!   trace. The PNGs of `--out` are written beside it.
//! - `prism trace --html OUT.html`: the frame with the traced pixel circled, the pixel's
//!   neighbourhood enlarged, and the trace.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use prism::output::write_atomically;
use prism_gpu::compare::SceneComparison;

use crate::CliResult;

/// Writes the images and `index.html` into `dir` (created if missing); the page's path.
pub fn write_compare_page(c: &SceneComparison, dir: &Path) -> CliResult<PathBuf> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let written = c.write_images(dir)?;
    let inline = |name: &str| -> CliResult<Option<String>> {
        let Some(path) = written.iter().find(|p| p.file_name().is_some_and(|n| n == name)) else {
            return Ok(None);
        };
        let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(Some(format!("data:image/png;base64,{}", base64(&bytes))))
    };
    let images = Images {
        cpu: inline("cpu.png")?.unwrap_or_default(),
        gpu: inline("gpu.png")?.unwrap_or_default(),
        difference: inline("diff-difference.png")?.unwrap_or_default(),
        flip: inline("diff-flip.png")?.unwrap_or_default(),
        coverage: inline("diff-coverage.png")?,
    };
    let page = page(c, &images);
    let path = dir.join("index.html");
    write_atomically(&path, |tmp| std::fs::write(tmp, &page)).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(path)
}

/// The page's images, as `data:` URLs.
struct Images {
    cpu: String,
    gpu: String,
    difference: String,
    flip: String,
    coverage: Option<String>,
}

/// The explained pixels' numbered markers over the images, placed in percent of the image.
fn markers(c: &SceneComparison, w: u32, h: u32) -> String {
    let mut markers = String::new();
    for (k, e) in c.explanations.iter().enumerate() {
        let (x, y) = (
            (f64::from(e.x) + 0.5) / f64::from(w) * 100.0,
            (f64::from(e.y) + 0.5) / f64::from(h) * 100.0,
        );
        let _ = write!(
            markers,
            r##"<a class="marker" href="#pixel{k}" style="left:{x:.3}%;top:{y:.3}%" title="pixel ({}, {})">{}</a>"##,
            e.x,
            e.y,
            k + 1
        );
    }
    markers
}

/// The explained pixels, each a `<details>` with its explanation.
fn worst_pixels(c: &SceneComparison) -> String {
    let mut pixels = String::new();
    for (k, e) in c.explanations.iter().enumerate() {
        let _ = write!(
            pixels,
            "<details id=\"pixel{k}\" open><summary>{}. pixel ({}, {}): CPU {:?}, peer {:?}</summary><pre>{}</pre></details>",
            k + 1,
            e.x,
            e.y,
            e.cpu,
            e.gpu,
            escape(&e.to_string())
        );
    }
    if pixels.is_empty() {
        pixels = "<p>No pixel was explained (<code>--explain 0</code>, or the images are the same).</p>".into();
    }
    pixels
}

/// The whole page.
fn page(c: &SceneComparison, img: &Images) -> String {
    let (w, h) = (c.cpu.width, c.cpu.height);
    let title = format!("prism compare: {} on {}", c.scene, c.backend);
    let markers = markers(c, w, h);
    let mut heatmaps = figure(&img.flip, "FLIP error (perceptual, 0 black to 1 yellow)");
    if let Some(coverage) = &img.coverage {
        heatmaps += &figure(coverage, "coverage: where the two sides covered different objects");
    }
    let pixels = worst_pixels(c);
    let meta = format!(
        "{}<br>cube maps: CPU {}, peer {} ({} filtering); CPU texture arithmetic {}; CPU fill rule {}",
        escape(&c.adapter),
        c.cube_maps.cpu,
        c.cube_maps.gpu,
        c.cube_maps.filter,
        c.cube_maps.model,
        c.fill_rule
    );
    format!(
        r#"<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title><style>{STYLE}</style></head>
<body>
<h1>{title}</h1>
<p class="meta">{meta}</p>
<h2>CPU and peer</h2>
<div class="row">
{side_by_side}
</div>
<p class="note">Side by side: the CPU, the peer and their difference (amplified). Click one to show it in the viewer below.</p>
<div class="controls">
<button data-mode="cpu">CPU</button><button data-mode="gpu">peer</button><button data-mode="swipe" class="on">swipe</button><button data-mode="difference">difference (amplified)</button>
<input id="swipe" type="range" min="0" max="100" value="50" aria-label="swipe position">
</div>
<div id="viewer" class="viewer" style="aspect-ratio:{w}/{h}" data-mode="swipe">
<img id="cpu" src="{cpu}" alt="CPU image">
<img id="gpu" class="over" src="{gpu}" alt="peer image">
<img id="difference" class="over" src="{difference}" alt="amplified difference">
<div id="line" class="line"></div>
{markers}
</div>
<p class="note">{w}×{h}. Left of the swipe line the CPU, right of it the peer. Circled: the worst pixels, explained below.</p>
<h2>Heatmaps</h2>
<div class="row">{heatmaps}</div>
<h2>Report</h2>
{figures}
<pre>{report}</pre>
<h2>Worst pixels</h2>
{pixels}
<script>{SCRIPT}</script>
</body></html>
"#,
        side_by_side = [
            ("cpu", "CPU (prism)"),
            ("gpu", &format!("peer ({})", c.backend)),
            ("difference", "difference (amplified)")
        ]
        .map(|(id, caption)| format!(
            r#"<figure class="pane"><div class="frame" style="aspect-ratio:{w}/{h}" data-mode="{id}"><img data-copy="{id}" alt="{caption}">{markers}</div><figcaption>{caption}</figcaption></figure>"#
        ))
        .concat(),
        cpu = img.cpu,
        gpu = img.gpu,
        difference = img.difference,
        report = escape(&c.report.to_string()),
        figures = figures(&c.report),
    )
}

/// The report's figures as a table: per channel max and mean (1/255 steps), FLIP, PSNR,
/// identical pixels, coverage, and the verdict against the scene's tolerance.
fn figures(r: &prism_oracle::Report) -> String {
    let ch = r.channels.all();
    let cell = |k: usize| format!("{} / {:.3}", ch[k].max, ch[k].mean);
    let psnr = r.psnr_db.map_or("identical".to_string(), |p| format!("{p:.2} dB"));
    let coverage = r.coverage.as_ref().map_or("not compared".to_string(), |c| {
        format!(
            "{} mismatches ({} only CPU, {} only peer, {} other object)",
            c.mismatches, c.only_a, c.only_b, c.different_ids
        )
    });
    let rows = [
        ("max / mean, red", cell(0)),
        ("max / mean, green", cell(1)),
        ("max / mean, blue", cell(2)),
        ("max / mean, alpha", cell(3)),
        (
            "FLIP mean, median, 90th, 95th percentile",
            format!(
                "{:.4}, {:.4}, {:.4}, {:.4}",
                r.flip.mean, r.flip.p50, r.flip.p90, r.flip.p95
            ),
        ),
        ("PSNR", psnr),
        (
            "identical pixels",
            format!(
                "{} of {} ({:.2} %)",
                r.identical_pixels,
                r.pixel_count,
                100.0 * r.identical_fraction
            ),
        ),
        ("coverage", coverage),
        (
            "within the scene's tolerance",
            if r.passed() { "yes" } else { "no" }.to_string(),
        ),
    ];
    let mut t = String::from("<table class=\"figures\">");
    for (name, value) in rows {
        let _ = write!(t, "<tr><th>{name}</th><td>{}</td></tr>", escape(&value));
    }
    t + "</table>"
}

/// Writes the trace page to `path`: the frame (top row first) with image pixel `(x, y)` circled,
/// its 15×15 neighbourhood enlarged, and the trace's text.
pub fn write_trace_page(
    path: &Path,
    title: &str,
    frame: &image::RgbaImage,
    (x, y): (u32, u32),
    trace: &str,
) -> CliResult<()> {
    let (w, h) = frame.dimensions();
    let crop = image::RgbaImage::from_fn(15 * 12, 15 * 12, |i, j| {
        let edge = |k: u32| k.is_multiple_of(12) || k % 12 == 11;
        if i / 12 == 7 && j / 12 == 7 && (edge(i) || edge(j)) {
            return image::Rgba([255, 0, 255, 255]); // the traced pixel's outline
        }
        let (u, v) = ((x + i / 12).checked_sub(7), (y + j / 12).checked_sub(7));
        match (u, v) {
            (Some(u), Some(v)) if u < w && v < h => *frame.get_pixel(u, v),
            _ => image::Rgba([255, 255, 255, 255]),
        }
    });
    let (mx, my) = (
        (f64::from(x) + 0.5) / f64::from(w) * 100.0,
        (f64::from(y) + 0.5) / f64::from(h) * 100.0,
    );
    let title = escape(title);
    let page = format!(
        r#"<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title><style>{STYLE}</style></head>
<body>
<h1>{title}</h1>
<div class="row">
<div class="viewer" style="aspect-ratio:{w}/{h};width:min(100%,512px)"><img src="{frame}" alt="the frame"><span class="marker" style="left:{mx:.3}%;top:{my:.3}%"></span></div>
<figure><img src="{crop}" alt="the pixel's neighbourhood"><figcaption>15×15 pixels around ({x}, {y}), the traced one outlined</figcaption></figure>
</div>
<h2>Trace</h2>
<pre>{text}</pre>
<script>console.log('prism-report: ready');</script>
</body></html>
"#,
        frame = png_data_url(frame)?,
        crop = png_data_url(&crop)?,
        text = escape(trace),
    );
    write_atomically(path, |tmp| std::fs::write(tmp, &page)).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(())
}

/// An image as a PNG `data:` URL.
fn png_data_url(image: &image::RgbaImage) -> CliResult<String> {
    let mut png = std::io::Cursor::new(Vec::new());
    image
        .write_to(&mut png, image::ImageFormat::Png)
        .map_err(|e| format!("cannot encode a PNG: {e}"))?;
    Ok(format!("data:image/png;base64,{}", base64(png.get_ref())))
}

/// One captioned image.
fn figure(src: &str, caption: &str) -> String {
    format!("<figure><img src=\"{src}\" alt=\"{caption}\"><figcaption>{caption}</figcaption></figure>")
}

const STYLE: &str = "body{font:15px/1.45 system-ui,sans-serif;margin:24px auto;max-width:1100px;padding:0 16px;color:#222}\
h1{font-size:22px}h2{font-size:18px;margin-top:28px}.meta,.note{color:#555}\
.viewer{position:relative;width:min(100%,768px);background:#000}\
.viewer img{position:absolute;inset:0;width:100%;height:100%;image-rendering:pixelated}\
.viewer[data-mode=cpu] .over,.viewer[data-mode=gpu] #difference,.viewer[data-mode=swipe] #difference,\
.viewer[data-mode=difference] #gpu,.viewer:not([data-mode=swipe]) .line{display:none}\
.line{position:absolute;top:0;bottom:0;width:0;border-left:2px solid #fff;box-shadow:0 0 2px #000}\
.marker{position:absolute;width:22px;height:22px;margin:-11px 0 0 -11px;border:2px solid #f0f;border-radius:50%;\
color:#f0f;font-size:11px;text-align:center;line-height:22px;text-decoration:none;font-weight:bold}\
.controls{margin:8px 0}.controls button{margin-right:4px}.controls button.on{font-weight:bold}\
.row{display:flex;gap:16px;flex-wrap:wrap}figure{margin:0;width:min(100%,360px)}\
figure.pane{width:calc((100% - 32px) / 3);min-width:220px}.frame{position:relative;background:#000;cursor:pointer}.frame img{position:absolute;inset:0;width:100%;height:100%;image-rendering:pixelated}\
figure img{width:100%;image-rendering:pixelated}.figures{border-collapse:collapse;margin-bottom:12px}\
.figures th,.figures td{border:1px solid #ccc;padding:3px 8px;text-align:left;font-weight:normal}.figures th{background:#f5f5f5}pre{background:#f5f5f5;padding:8px;overflow-x:auto}";

const SCRIPT: &str = "const viewer=document.getElementById('viewer'),gpu=document.getElementById('gpu'),\
swipe=document.getElementById('swipe'),line=document.getElementById('line');\
function clip(){gpu.style.clipPath=viewer.dataset.mode==='swipe'?'inset(0 0 0 '+swipe.value+'%)':'none';\
line.style.left=swipe.value+'%';}\
for(const b of document.querySelectorAll('button[data-mode]')){b.addEventListener('click',()=>{\
viewer.dataset.mode=b.dataset.mode;for(const o of document.querySelectorAll('button[data-mode]'))\
o.classList.toggle('on',o===b);clip();});}\
swipe.addEventListener('input',()=>{viewer.dataset.mode='swipe';clip();});clip();\
for(const f of document.querySelectorAll('.frame')){f.addEventListener('click',e=>{if(e.target.closest('.marker'))return;\
document.querySelector('button[data-mode='+f.dataset.mode+']').click();viewer.scrollIntoView();});}\
const copies=[...document.querySelectorAll('img[data-copy]')];\
for(const i of copies){i.src=document.getElementById(i.dataset.copy).src;}\
Promise.all(copies.map(i=>i.decode())).then(()=>console.log('prism-report: ready, '+copies.length+' side by side'),\
e=>console.error('prism-report: a side-by-side image did not decode: '+e));";

/// `s` with `&`, `<`, `>` and `"` escaped for HTML text and attributes.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Standard base64 with padding (RFC 4648 §4).
fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = u32::from(b[0]) << 16 | u32::from(b[1]) << 8 | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(ALPHABET[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_is_rfc_4648() {
        // RFC 4648 §10's test vectors.
        let cases = [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ];
        for (plain, encoded) in cases {
            assert_eq!(base64(plain.as_bytes()), encoded);
        }
    }

    #[test]
    fn text_is_escaped() {
        assert_eq!(escape("a < b && \"c\" > d"), "a &lt; b &amp;&amp; &quot;c&quot; &gt; d");
    }
}
