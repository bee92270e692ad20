//! The numbers each figure labels, checked against the optics module, independent computations
//! in f64, and the core's cube-map face selection.

use glam::Vec3;
use prism::texture::{Face, FaceTie, select_face};
use prism_figures::cube_faces::FACES;
use prism_figures::fresnel::worst_schlick_error;
use prism_figures::refraction_vector::Construction;
use prism_figures::{Diagram, Options, PipelineCounts, draw};
use prism_shaders::materials::{AIR, CROWN_GLASS, MATERIALS, Material, WATER};
use prism_shaders::{glsl, optics};

#[test]
fn critical_labels_are_the_optics_critical_angles() {
    let fig = draw(Diagram::Critical, &Options::default());
    let mut labelled = 0;
    for m in MATERIALS {
        let label = fig.number(&format!("critical angle: {}", m.name));
        match optics::critical_angle(m.index, AIR.index) {
            Some(theta) => {
                let label = label.unwrap_or_else(|| panic!("{}: no critical angle labelled", m.name));
                assert_eq!(label, f64::from(theta.to_degrees()), "{}", m.name);
                // And Snell's law directly: sin θc = n_air / n.
                let direct = (f64::from(AIR.index) / f64::from(m.index)).asin().to_degrees();
                assert!((label - direct).abs() < 1e-4, "{}: {label} against {direct}", m.name);
                labelled += 1;
            }
            None => assert_eq!(label, None, "{} is not denser than air", m.name),
        }
    }
    assert_eq!(
        labelled, 4,
        "water, fused quartz, crown glass and dense flint glass have one"
    );
}

/// `max |schlick - fresnel_exact.r|` over 0°..=90° and where it is, scanned every 0.0001°.
fn dense_scan(n1: f32, n2: f32) -> (f64, f64) {
    let steps = 900_000;
    let mut worst = (-1.0, 0.0);
    for k in 0..=steps {
        let deg = 90.0 * f64::from(k) / f64::from(steps);
        let theta = deg.to_radians() as f32;
        let exact = optics::fresnel_exact(n1, n2, theta).r;
        let error = f64::from((optics::schlick(n1, n2, theta.cos()) - exact).abs());
        if error > worst.0 {
            worst = (error, deg);
        }
    }
    worst
}

#[test]
fn fresnel_marks_schlicks_worst_error_where_a_dense_scan_finds_it() {
    let fig = draw(Diagram::Fresnel, &Options::default());
    for m in MATERIALS {
        let error = fig.number(&format!("schlick max error: {}", m.name)).unwrap();
        let at = fig.number(&format!("schlick max error angle: {}", m.name)).unwrap();
        let (dense_error, dense_at) = dense_scan(AIR.index, m.index);
        assert!(
            (error - dense_error).abs() < 1e-6,
            "{}: marked {error}, dense scan {dense_error}",
            m.name
        );
        assert!(
            (at - dense_at).abs() < 0.01,
            "{}: marked at {at}°, dense scan at {dense_at}°",
            m.name
        );
    }
    // The documented worst error of crown glass (`optics::schlick`'s table): 0.0345 at 85.1°.
    let (e, at) = worst_schlick_error(AIR.index, CROWN_GLASS.index);
    assert!((e - 0.0345).abs() < 5e-5 && (at - 85.1).abs() < 0.05, "{e} at {at}");
}

#[test]
fn one_material_panel_marks_the_same_error() {
    let all = draw(Diagram::Fresnel, &Options::default());
    let water = draw(
        Diagram::Fresnel,
        &Options {
            material: Some(WATER),
            ..Options::default()
        },
    );
    assert_eq!(water.numbers.0.len(), 2);
    assert_eq!(
        water.number("schlick max error: water"),
        all.number("schlick max error: water")
    );
}

#[test]
fn snell_labels_the_refracted_angle_or_total_internal_reflection() {
    for (from, to, angle) in [
        (AIR, CROWN_GLASS, 40.0f32),
        (WATER, AIR, 30.0),
        (CROWN_GLASS, AIR, 60.0),
    ] {
        let fig = draw(
            Diagram::Snell,
            &Options {
                from,
                to,
                angle_deg: angle,
                ..Options::default()
            },
        );
        assert_eq!(fig.number("theta_i"), Some(f64::from(angle)));
        assert_eq!(fig.number("theta_r"), Some(f64::from(angle)));
        let sin_t = f64::from(from.index) / f64::from(to.index) * f64::from(angle).to_radians().sin();
        match fig.number("theta_t") {
            Some(t) => {
                assert!(sin_t <= 1.0);
                assert!((t - sin_t.asin().to_degrees()).abs() < 1e-4, "{t}");
                let r = fig.number("R").unwrap();
                assert!((r + fig.number("T").unwrap() - 1.0).abs() < 1e-6);
            }
            None => {
                assert!(sin_t > 1.0, "{} → {} at {angle}° is not TIR", from.name, to.name);
                assert_eq!(fig.number("R"), Some(1.0));
                assert!(fig.number("critical angle").unwrap() < f64::from(angle));
            }
        }
    }
}

#[test]
fn refraction_construction_sums_to_glsl_refract() {
    for (from, to, angle) in [
        (AIR, CROWN_GLASS, 40.0f32),
        (AIR, WATER, 75.0),
        (CROWN_GLASS, AIR, 30.0),
    ] {
        let k = Construction::new(from.index, to.index, angle);
        let t = k.t.unwrap();
        // The two drawn parts add up to T, and T is GLSL's refract(-L, N, K).
        let sum = -k.k * k.l + k.n_coefficient() * k.n;
        assert!((sum - t).length() < 1e-6, "{sum} against {t}");
        assert!((glsl::refract(-k.l, k.n, k.k) - t).length() < 1e-6);
        let fig = draw(
            Diagram::RefractionVector,
            &Options {
                from,
                to,
                angle_deg: angle,
                ..Options::default()
            },
        );
        let sin_t = f64::from(from.index) / f64::from(to.index) * f64::from(angle).to_radians().sin();
        let theta_t = fig.number("theta_t").unwrap();
        assert!((theta_t - sin_t.asin().to_degrees()).abs() < 1e-3, "{theta_t}");
        assert_eq!(fig.number("T.x"), Some(f64::from(t.x)));
    }
    let tir = Construction::new(CROWN_GLASS.index, AIR.index, 60.0);
    assert!(tir.t.is_none() && tir.radicand < 0.0);
}

#[test]
fn cube_face_table_is_the_cores_face_selection() {
    let layers = [Face::PosX, Face::NegX, Face::PosY, Face::NegY, Face::PosZ, Face::NegZ];
    for (row, face) in FACES.iter().zip(layers) {
        for (s, t) in [(0.5f32, 0.5f32), (0.125, 0.25), (0.875, 0.625), (0.25, 0.875)] {
            let d = row.direction(s, t);
            let hit = select_face(d * 3.0, FaceTie::PreferZ).unwrap();
            assert_eq!(hit.face, face, "{} at s {s} t {t}: {d}", row.name);
            assert!(
                (hit.s - s).abs() < 1e-6 && (hit.t - t).abs() < 1e-6,
                "{}: {hit:?}",
                row.name
            );
        }
        assert_eq!(row.major.dot(row.s_dir), 0.0);
        assert_eq!(row.major.dot(row.t_dir), 0.0);
        assert_eq!(row.s_dir.cross(row.t_dir).abs(), row.major.abs());
    }
    assert_eq!(FACES.iter().map(|f| f.major).sum::<Vec3>(), Vec3::ZERO);
}

#[test]
fn pipeline_labels_the_counts_it_is_given() {
    let counts = PipelineCounts {
        vertices_shaded: 12,
        triangles_in: 34,
        triangles_culled: 5,
        fragments_written: 1_234_567,
        ..PipelineCounts::default()
    };
    let fig = draw(
        Diagram::Pipeline,
        &Options {
            counts,
            ..Options::default()
        },
    );
    assert_eq!(fig.number("vertices shaded"), Some(12.0));
    assert_eq!(fig.number("triangles in"), Some(34.0));
    assert_eq!(fig.number("culled"), Some(5.0));
    assert_eq!(fig.number("fragments written"), Some(1_234_567.0));
    assert_eq!(fig.number("fragments killed"), Some(0.0));
}

#[test]
fn materials_by_name_reach_every_figure() {
    // Every figure draws for every material pair without NaN in its numbers.
    for from in [AIR, CROWN_GLASS] {
        for to in MATERIALS {
            for d in [Diagram::Snell, Diagram::RefractionVector] {
                let fig = draw(
                    d,
                    &Options {
                        from,
                        to,
                        angle_deg: 89.0,
                        ..Options::default()
                    },
                );
                assert!(
                    fig.numbers.0.iter().all(|n| n.value.is_finite()),
                    "{d} {} → {}",
                    from.name,
                    to.name
                );
            }
        }
    }
    assert_eq!(Material::by_name("crown glass").unwrap(), CROWN_GLASS);
}
