//! `prism render`: the built-in scene, every override, float and turntable output, and output that is written whole or not at all.

use super::*;

#[test]
fn render_with_no_arguments_draws_the_builtin_scene_anywhere() {
    let dir = temp_dir("default");
    let o = run_in(&dir, &["render"]);
    assert_ok(&o);
    assert_eq!(png_size(&dir.join("prism.png")), (512, 512));
    // The same image as rendering the asset file itself.
    let o = run_in(&dir, &["render", &scene("chromatic"), "-o", "file.png"]);
    assert_ok(&o);
    assert!(std::fs::read(dir.join("prism.png")).unwrap() == std::fs::read(dir.join("file.png")).unwrap());
    assert_no_temporaries(&dir);
}

#[test]
fn every_override_is_accepted_and_changes_the_image() {
    let dir = temp_dir("overrides");
    // A tiny OBJ with normals, and one without.
    std::fs::write(
        dir.join("tri.obj"),
        "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n",
    )
    .unwrap();
    let env = format!("{ROOT}/assets/env");
    let base = ["render", "--size", "48x32"];
    let o = run_in(&dir, &[&base[..], &["-o", "base.png"]].concat());
    assert_ok(&o);
    assert_eq!(png_size(&dir.join("base.png")), (48, 32));
    let reference = std::fs::read(dir.join("base.png")).unwrap();
    let cases: &[&[&str]] = &[
        &["--mesh", "tri.obj"],
        &["--shader", "fresnel"],
        &["--shader", "phong-refract"],
        &["--shader", "plain"],
        &["--eye", "0,2,3"],
        &["--target", "0.3,0,0"],
        &["--up", "1,1,0"],
        &["--fovy", "60"],
        &["--near", "2.8"],
        &["--far", "3.0"],
        &["--eta", "0.9"],
        &["--eta-rgb", "0.5,0.67,0.8"],
        &["--fresnel-power", "0.5"],
        &["--seamless", "false"],
        &["--cull", "front"],
        &["--clear", "1,0,0,1"],
        &["--per-fragment"],
    ];
    for (i, extra) in cases.iter().enumerate() {
        let out = format!("case{i}.png");
        let o = run_in(&dir, &[&base[..], extra, &["-o", &out]].concat());
        assert_ok(&o);
        let image = std::fs::read(dir.join(&out)).unwrap();
        assert!(image != reference, "{extra:?} did not change the image");
    }
    // Overrides that must not change this image: the environment read from the committed files
    // (identical to the procedural one), the thread count, and the fill rule here is exercised
    // for acceptance.
    for extra in [
        &["--env", env.as_str()][..],
        &["--threads", "2"],
        &["--fill-rule", "gl"],
        &["--fill-rule", "vulkan"],
        &["--seamless", "true"],
    ] {
        let o = run_in(&dir, &[&base[..], extra, &["-o", "same.png"]].concat());
        assert_ok(&o);
    }
    let o = run_in(
        &dir,
        &[&base[..], &["--env", &env, "--threads", "2", "-o", "same.png"]].concat(),
    );
    assert_ok(&o);
    assert!(
        std::fs::read(dir.join("same.png")).unwrap() == reference,
        "--env assets/env or --threads changed the image"
    );
}

#[test]
fn mesh_without_normals_warns() {
    let dir = temp_dir("warn");
    std::fs::write(dir.join("bare.obj"), "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    let o = run_in(&dir, &["render", "--size", "16x16", "--mesh", "bare.obj"]);
    assert_ok(&o);
    assert!(
        stderr(&o).contains("warning") && stderr(&o).contains("no normals"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn float_output_writes_exr() {
    let dir = temp_dir("exr");
    let o = run_in(&dir, &["render", "--size", "24x16", "-o", "a.png", "--float", "a.exr"]);
    assert_ok(&o);
    let img = image::open(dir.join("a.exr")).unwrap();
    assert_eq!((img.width(), img.height()), (24, 16));
    assert!(matches!(img, image::DynamicImage::ImageRgba32F(_)), "{:?}", img.color());
}

#[test]
fn turntable_writes_numbered_frames() {
    let dir = temp_dir("turntable");
    let o = run_in(
        &dir,
        &["render", "--size", "16x16", "--turntable", "3", "-o", "spin.png"],
    );
    assert_ok(&o);
    for i in 0..3 {
        assert_eq!(png_size(&dir.join(format!("spin_{i:03}.png"))), (16, 16));
    }
    assert!(std::fs::read(dir.join("spin_000.png")).unwrap() != std::fs::read(dir.join("spin_001.png")).unwrap());
    assert!(!dir.join("spin.png").exists());
}

#[test]
fn output_is_atomic() {
    let dir = temp_dir("atomic");
    // A failed render leaves an existing output untouched.
    std::fs::write(dir.join("keep.png"), b"old").unwrap();
    let o = run_in(&dir, &["render", "--mesh", "nothere.obj", "-o", "keep.png"]);
    assert_fails(&o, "nothere.obj");
    assert_eq!(std::fs::read(dir.join("keep.png")).unwrap(), b"old");
    // A write that cannot happen fails with the file named, and leaves no temporary file.
    let o = run_in(&dir, &["render", "--size", "8x8", "-o", "no-such-dir/out.png"]);
    assert_fails(&o, "no-such-dir/out.png");
    // A successful render replaces the file whole, with no temporary left beside it.
    let o = run_in(&dir, &["render", "--size", "8x8", "-o", "keep.png"]);
    assert_ok(&o);
    assert_eq!(png_size(&dir.join("keep.png")), (8, 8));
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, vec!["keep.png".to_string()]);
}

#[test]
fn turntable_writes_an_animated_png_of_every_frame() {
    let dir = temp_dir("turntable-apng");
    let o = run_in(
        &dir,
        &["render", "--size", "16x12", "--turntable", "4", "-o", "spin.png"],
    );
    assert_ok(&o);
    assert!(stderr(&o).contains("spin.apng"), "{}", stderr(&o));
    let file = std::fs::File::open(dir.join("spin.apng")).unwrap();
    let mut reader = png::Decoder::new(std::io::BufReader::new(file)).read_info().unwrap();
    let control = reader.info().animation_control.expect("an animated PNG");
    assert_eq!((control.num_frames, control.num_plays), (4, 0));
    let (w, h) = (reader.info().width, reader.info().height);
    assert_eq!((w, h), (16, 12));
    let mut buf = vec![0; reader.output_buffer_size()];
    for i in 0..4 {
        let info = reader.next_frame(&mut buf).unwrap_or_else(|e| panic!("frame {i}: {e}"));
        // Each animation frame is the numbered PNG of the same frame.
        let still = image::open(dir.join(format!("spin_{i:03}.png"))).unwrap().to_rgba8();
        assert_eq!(&buf[..info.buffer_size()], still.as_raw().as_slice(), "frame {i}");
    }
    assert!(reader.next_frame(&mut buf).is_err(), "more than 4 frames");
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("tmp"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}
