//! What a scene's frame does beyond its golden: threads, sorting, clipping, the sky, traces,
//! the framebuffer's checks, the ablations and the prepared forms of a scene.

use super::*;

/// Same image for any number of threads, and the sky is what the shaders see: a Fresnel object
/// with Eta = 1 and FresnelPower large enough refracts straight through, matching the sky.
#[test]
fn threads_do_not_change_the_image() {
    let scene = Scene::load(&Path::new(ROOT).join("assets/scenes/transparency.toml")).unwrap();
    let opts = |t| RenderOptions {
        size: Some((96, 96)),
        threads: Some(t),
        ..Default::default()
    };
    let a = render::render_scene(&scene, &opts(1)).unwrap().framebuffer.to_rgba8();
    let b = render::render_scene(&scene, &opts(3)).unwrap().framebuffer.to_rgba8();
    assert!(a == b);
}

#[test]
fn invisible_glass_shows_the_sky_behind_it() {
    let text = "size = [64, 64]\n[background]\nsky = true\n[pipeline]\nseamless = true\n\
                [[objects]]\nmesh = { kind = \"icosphere\", level = 3 }\nshader = \"fresnel\"\nper_fragment = true\n\
                eta = 1.0\nfresnel_power = 1000.0\n";
    let scene = Scene::from_toml(text, "glass.toml", Path::new(".")).unwrap();
    let with = render::render_scene(&scene, &RenderOptions::default())
        .unwrap()
        .framebuffer
        .to_rgba8();
    let mut empty = scene.clone();
    empty.objects[0].opacity = 0.0; // drawn, fully transparent: the sky alone
    let sky = render::render_scene(&empty, &RenderOptions::default())
        .unwrap()
        .framebuffer
        .to_rgba8();
    let worst = with.iter().zip(&sky).map(|(a, b)| a.abs_diff(*b)).max().unwrap();
    assert!(worst <= 2, "Eta = 1 glass differs from the sky by {worst}/255");
}

/// Translucent objects are drawn after the opaque ones, farthest first.
#[test]
fn translucent_objects_are_sorted_back_to_front() {
    let scene = Scene::load(&Path::new(ROOT).join("assets/scenes/transparency.toml")).unwrap();
    let p = render::prepare(&scene).unwrap();
    let first_translucent = p.objects.iter().position(|o| o.translucent).unwrap();
    assert!(p.objects[..first_translucent].iter().all(|o| !o.translucent));
    let depths: Vec<f32> = p.objects[first_translucent..].iter().map(|o| o.eye_depth).collect();
    assert!(depths.windows(2).all(|w| w[0] <= w[1]), "{depths:?}");
    for o in &p.objects[first_translucent..] {
        assert!(!o.state.depth.write && o.state.depth.test);
        assert_eq!(o.state.blend, Some(prism::state::BlendState::ALPHA));
    }
}

/// The near-plane scene really cuts triangles at the near plane.
#[test]
fn near_plane_scene_clips() {
    let scene = Scene::load(&Path::new(ROOT).join("assets/scenes/near-plane.toml")).unwrap();
    let r = render::render_scene(
        &scene,
        &RenderOptions {
            size: Some((64, 64)),
            ..Default::default()
        },
    )
    .unwrap();
    assert!(r.total.stats.triangles_clipped > 0);
}

/// An OBJ without normals gets smooth normals and a warning.
#[test]
fn obj_without_normals_warns() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    std::fs::write(dir.join("tri.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    let text = "[[objects]]\nmesh = { kind = \"obj\", path = \"tri.obj\" }\n";
    let scene = Scene::from_toml(text, "x.toml", &dir).unwrap();
    let p = render::prepare(&scene).unwrap();
    assert_eq!(p.warnings.len(), 1, "{:?}", p.warnings);
    assert!(p.warnings[0].contains("no normals"));
}

/// A missing mesh file is an error naming the file, not a panic.
#[test]
fn missing_mesh_names_the_file() {
    let text = "[[objects]]\nmesh = { kind = \"obj\", path = \"nope.obj\" }\n";
    let scene = Scene::from_toml(text, "x.toml", Path::new("/nonexistent")).unwrap();
    let e = render::prepare(&scene).unwrap_err().to_string();
    assert!(e.contains("nope.obj"), "{e}");
}

/// The last written fragment's stored value is the rendered image's pixel, at a pixel on the
/// glass sphere (its centre) and one of the sky (a corner).
#[test]
fn traced_stored_value_is_the_rendered_pixel() {
    let mut p = render::prepare(&Scene::builtin()).expect("prepare");
    p.set_size(64, 64).expect("size");
    let options = RenderOptions::default();
    let image = render::render_prepared(&p, &options).expect("render").framebuffer;
    for (x, y) in [(32, 32), (1, 62)] {
        let (_, fragments) = prism_scene::trace::trace_pixel(&p, &options, (x, y)).expect("trace");
        let last = fragments.iter().rev().find_map(|f| f.written_unorm8).expect("a write");
        assert_eq!(
            last,
            prism::framebuffer::pack_unorm8(image.color_at(x, y)),
            "pixel ({x}, {y})"
        );
        // Every object is opaque, so the sky is drawn last, behind the sphere: shaded (one
        // lookup) where the background shows, failed by the depth test unshaded where not.
        let sky = fragments.last().expect("fragments");
        assert_eq!(sky.draw, "sky");
        let behind_the_glass = (x, y) == (32, 32);
        assert_eq!(sky.depth_test == "failed", behind_the_glass, "{sky:?}");
        assert_eq!(sky.lookups.len(), usize::from(!behind_the_glass), "{sky:?}");
    }
    let (_, centre) = prism_scene::trace::trace_pixel(&p, &options, (32, 32)).expect("trace");
    let glass = centre.iter().find(|f| f.draw == "glass sphere").expect("the sphere");
    // The chromatic shader: three one-channel refraction lookups and one reflection.
    assert_eq!(glass.lookups.len(), 4, "{glass:?}");
    let hit = glass.lookups[0].texel.as_ref().expect("a face");
    assert!(hit.weights.iter().all(|w| (0.0..1.0).contains(w)));
    assert!(glass.written.is_some());
}

#[test]
fn the_framebuffer_is_checked_with_its_format_before_it_is_allocated() {
    // RGBA8 at 16384² fits; RGBA32F with coverage (10 GiB) does not.
    let text = "size = [16384, 16384]\n[environment]\nsize = 16\n[[objects]]\nmesh = { kind = \"cube\" }\n";
    let scene = Scene::from_toml(text, "t.toml", Path::new(".")).unwrap();
    let prepared = render::prepare(&scene).unwrap();
    let options = RenderOptions {
        format: ColorFormat::Rgba32Float,
        coverage: true,
        ..RenderOptions::default()
    };
    match render::render_prepared(&prepared, &options) {
        Err(render::RenderError::Limit(e)) => {
            let e = e.to_string();
            assert!(
                e.starts_with("t.toml:1:8: size: the scene needs about 10.0 GiB (framebuffer 10.0 GiB"),
                "{e}"
            );
        }
        other => panic!("{:?}", other.map(|_| ())),
    }
}

#[test]
fn every_ablation_leaves_every_scene_the_same() {
    // `prism bench --ablate` times work the skips leave out; it must not change the image.
    for file in scene_files() {
        let scene = Scene::load(&file).unwrap_or_else(|e| panic!("{e}"));
        let mut prepared = render::prepare(&scene).unwrap();
        let (w, h) = golden_size(scene.width, scene.height);
        prepared.set_size(w / 2, h / 2).unwrap();
        let draw = |p: &render::PreparedScene, options: &RenderOptions| {
            let r = render::render_prepared(p, options).unwrap();
            let f = &r.framebuffer;
            (f.to_rgba8(), r.total.stats.fragments_written)
        };
        let plain = draw(&prepared, &RenderOptions::default());
        for ablation in Ablation::ALL {
            let (mut p, mut options) = (prepared.clone(), RenderOptions::default());
            ablation.apply(&mut p, &mut options);
            assert_ne!(
                (&p.objects.iter().map(|o| o.state).collect::<Vec<_>>(), options),
                (
                    &prepared.objects.iter().map(|o| o.state).collect::<Vec<_>>(),
                    RenderOptions::default()
                ),
                "{ablation:?} changed nothing"
            );
            let ablated = draw(&p, &options);
            assert!(
                ablated.0 == plain.0,
                "{}: {ablation:?} changed the image",
                file.display()
            );
            // The sky drawn first also writes the samples the objects then cover.
            if ablation == Ablation::SkyLast && prepared.sky_behind() {
                assert!(ablated.1 > plain.1, "{}: {ablation:?}", file.display());
            } else {
                assert_eq!(ablated.1, plain.1, "{}: {ablation:?}", file.display());
            }
            assert_eq!(Ablation::parse(ablation.name()), Ok(ablation));
        }
    }
    assert!(Ablation::parse("sky").unwrap_err().contains("channel-lookups"));
}

/// The sky box drawn behind opaque objects (last, `LEQUAL` on the far plane) draws the image and
/// the coverage that it draws first, single-sampled, multisampled and mipmapped, and it is
/// shaded only where the objects left the background.
#[test]
fn the_sky_behind_the_objects_draws_what_the_sky_first_draws() {
    let mut behind = 0;
    for file in scene_files() {
        let scene = Scene::load(&file).unwrap_or_else(|e| panic!("{e}"));
        let (w, h) = golden_size(scene.width, scene.height);
        for (samples, mipmaps) in [(1, false), (4, false), (1, true)] {
            let mut s = scene.clone();
            (s.settings.samples, s.settings.mipmaps) = (samples, mipmaps);
            let mut p = render::prepare(&s).unwrap();
            p.set_size(w / 2, h / 2).unwrap();
            let draw = |sky_first| {
                let options = RenderOptions {
                    coverage: true,
                    sky_first,
                    ..Default::default()
                };
                let r = render::render_prepared(&p, &options).unwrap();
                let sky = r.draws.iter().position(|d| d.name == "sky");
                let shaded = sky.map(|k| r.draws[k].report.stats.fragments_shaded);
                (r.oracle_images(), sky, shaded, r.draws.len())
            };
            let (first, last) = (draw(true), draw(false));
            let case = format!("{} ({samples} samples, mipmaps {mipmaps})", file.display());
            assert!(first.0 == last.0, "{case}: the image or coverage differs");
            if p.sky_behind() {
                behind += 1;
                assert_eq!((first.1, last.1), (Some(0), Some(last.3 - 1)), "{case}: draw order");
                assert!(last.2 < first.2, "{case}: the sky shaded under the objects");
            } else {
                assert_eq!(first.1, last.1, "{case}");
            }
        }
    }
    assert!(behind >= 3, "the sky went behind in only {behind} cases");
}

/// A scene prepared with another's environment (`prepare_like`, as the sweep prepares its
/// variants) draws exactly what it draws prepared alone, mipmapped or not, and one whose
/// environment comes from elsewhere loads its own.
#[test]
fn prepare_like_draws_what_prepare_draws() {
    let scene = Scene::load(&Path::new(ROOT).join("assets/scenes/chromatic.toml")).unwrap();
    let small = |mut s: Scene, mipmaps: bool| {
        (s.width, s.height) = (64, 48);
        s.settings.mipmaps = mipmaps;
        s
    };
    let pipeline = Pipeline::new();
    let draw = |p: &render::PreparedScene| {
        render::render_with(&pipeline, p, &RenderOptions::default())
            .unwrap()
            .framebuffer
            .to_rgba8()
    };
    let loaded = render::prepare(&small(scene.clone(), true)).unwrap();
    for mipmaps in [false, true] {
        let variant = small(scene.clone(), mipmaps);
        let like = render::prepare_like(&variant, &loaded).unwrap();
        assert_eq!(like.mip_levels.is_some(), mipmaps);
        assert!(
            draw(&like) == draw(&render::prepare(&variant).unwrap()),
            "mipmaps {mipmaps}"
        );
    }
    let mut elsewhere = small(scene.clone(), false);
    elsewhere.environment = prism_scene::EnvironmentSource::Procedural { size: 32 };
    let like = render::prepare_like(&elsewhere, &loaded).unwrap();
    assert_eq!(like.environment.size(), 32, "the other scene's environment was taken");
    assert!(draw(&like) == draw(&render::prepare(&elsewhere).unwrap()));
}

/// A frame drawn into an earlier frame's buffers (`render_reusing`) is the frame drawn into new
/// ones: colour, depth and coverage, blended and multisampled; buffers of another size are
/// replaced.
#[test]
fn a_frame_into_recycled_buffers_is_a_frame_into_new_ones() {
    let pipeline = Pipeline::new();
    let cases = [
        ("transparency.toml", 1, true, true),
        ("chromatic.toml", 4, true, false),
        ("tir.toml", 1, false, false),
    ];
    for (name, samples, coverage, sky) in cases {
        let mut scene = Scene::load(&Path::new(ROOT).join("assets/scenes").join(name)).unwrap();
        scene.settings.samples = samples;
        // Without the sky, the clear colour shows around the object.
        scene.background.sky = sky;
        let mut p = render::prepare(&scene).unwrap();
        p.set_size(72, 56).unwrap();
        let options = RenderOptions {
            coverage,
            ..Default::default()
        };
        let fresh = render::render_with(&pipeline, &p, &options).unwrap();
        // Buffers another frame drew into: the object nearer and off centre on another
        // background, with coverage.
        let mut other = p.clone();
        let camera = p.scene.camera;
        let eye = camera.target + (camera.eye - camera.target) * 0.6 + glam::Vec3::new(0.4, 0.3, 0.0);
        other.set_camera(prism_scene::Camera { eye, ..camera }).unwrap();
        other.clear = glam::Vec4::new(1.0, 0.0, 1.0, 1.0);
        let with_coverage = RenderOptions {
            coverage: true,
            ..Default::default()
        };
        let dirty = render::render_with(&pipeline, &other, &with_coverage).unwrap();
        let mut small = p.clone();
        small.set_size(8, 8).unwrap();
        let too_small = render::render_with(&pipeline, &small, &options).unwrap();
        for last in [dirty.framebuffer, too_small.framebuffer] {
            let size = (last.width(), last.height());
            let again = render::render_reusing(&pipeline, &p, &options, Some(last)).unwrap();
            let at = format!("{name} into a {size:?} frame's buffers");
            let ((a, ca), (b, cb)) = (fresh.oracle_images(), again.oracle_images());
            assert!(a.data == b.data, "{at}: colour differs");
            assert!(
                ca.ids == cb.ids && ca.primitives == cb.primitives,
                "{at}: coverage differs"
            );
            assert!(ca.samples == cb.samples, "{at}: sample coverage differs");
            let (f, g) = (&fresh.framebuffer, &again.framebuffer);
            assert_eq!(g.samples(), samples, "{at}");
            for (x, y) in (0..72).flat_map(|x| (0..56).map(move |y| (x, y))) {
                assert_eq!(
                    f.depth_at(x, y).to_bits(),
                    g.depth_at(x, y).to_bits(),
                    "{at}: depth at ({x}, {y})"
                );
            }
        }
    }
}

/// The sky's rays eight at a time (its lane fragment stage) are its rays one at a time, bit for
/// bit, for the scenes' projections at several sizes and for NDC on and off the screen: zeros of
/// both signs, subnormals, the screen's edges, huge values, infinities and NaN.
#[test]
fn the_skys_rays_in_lanes_are_its_rays_one_at_a_time() {
    use glam::Vec2;
    let special = [
        0.0,
        -0.0,
        1e-40,
        -1e-40,
        1.0,
        -1.0,
        0.999_999_94,
        -0.3,
        0.7,
        3e38,
        -3e38,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::NAN,
    ];
    let mut compared = 0;
    for file in scene_files() {
        let mut scene = Scene::load(&file).unwrap_or_else(|e| panic!("{e}"));
        scene.background.sky = true;
        for (w, h) in [(64, 64), (96, 40), (17, 203)] {
            let mut p = render::prepare(&scene).unwrap();
            p.set_size(w, h).unwrap();
            let sky = p.sky.as_ref().expect("a sky");
            let pairs: Vec<(f32, f32)> = special.iter().flat_map(|&x| special.map(|y| (x, y))).collect();
            for (k, chunk) in pairs.chunks(8).enumerate() {
                let mut lanes = [[0.0; 8]; 2];
                for (l, &(x, y)) in chunk.iter().enumerate() {
                    (lanes[0][l], lanes[1][l]) = (x, y);
                }
                let rays = sky.ray8(lanes[0], lanes[1]);
                for (l, &(x, y)) in chunk.iter().enumerate() {
                    let want = sky.ray(Vec2::new(x, y));
                    let got = rays.lane(l);
                    let bits = |v: glam::Vec3| v.to_array().map(f32::to_bits);
                    assert_eq!(bits(got), bits(want), "{} {w}x{h} group {k} lane {l}", file.display());
                    compared += 1;
                }
            }
        }
    }
    assert!(compared > 1000, "only {compared} rays compared");
}
