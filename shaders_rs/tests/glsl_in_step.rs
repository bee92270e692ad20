//! The slides' GLSL (`*.vert`, `*.frag`) and the Rust forms stay in step: every GLSL statement
//! that a Rust line carries as its comment is in the GLSL file, and the GLSL's parameter
//! uniforms are the Rust struct's fields with the same defaults.

use prism_shaders::{Chromatic, Fresnel, chromatic, fresnel};

/// `s` with every run of whitespace made one space.
fn squeeze(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// The GLSL statements written as trailing comments on the code lines of `rust` (its tests
/// left out), each without its `;`. A slide `const` whose initialiser reads a uniform is a plain
/// local in GLSL 1.40, so a leading `const ` is dropped.
fn commented_statements(rust: &str) -> Vec<String> {
    let code = rust.split("#[cfg(test)]").next().unwrap_or(rust);
    let mut out = Vec::new();
    for line in code.lines() {
        let trimmed = line.trim_start();
        if trimmed.starts_with("//") {
            continue;
        }
        let Some((_, comment)) = line.split_once("// ") else {
            continue;
        };
        if !comment.trim_end().ends_with(';') {
            continue;
        }
        for statement in comment.split(';').map(str::trim).filter(|s| !s.is_empty()) {
            out.push(squeeze(statement.strip_prefix("const ").unwrap_or(statement)));
        }
    }
    out
}

/// `uniform float NAME = VALUE;` declarations of `glsl`, in order.
fn float_uniforms(glsl: &str) -> Vec<(String, f32)> {
    glsl.lines()
        .filter_map(|l| l.trim().strip_prefix("uniform float "))
        .map(|rest| {
            let (decl, _) = rest.split_once(';').expect("a declaration ends with ;");
            let (name, value) = decl.split_once('=').expect("a parameter has the slide's value");
            (name.trim().to_string(), value.trim().parse().expect("a float literal"))
        })
        .collect()
}

fn assert_statements_in(rust: &str, glsl: &[&str]) {
    let glsl = squeeze(&glsl.concat());
    let statements = commented_statements(rust);
    assert!(statements.len() >= 8, "too few statements found: {statements:?}");
    for s in statements {
        assert!(
            glsl.contains(&format!("{s};")),
            "`{s};` is in the Rust comments, not in the GLSL"
        );
    }
}

#[test]
fn chromatic_glsl_has_every_statement_of_the_rust_form() {
    assert_statements_in(
        include_str!("../src/chromatic.rs"),
        &[chromatic::GLSL_VERTEX, chromatic::GLSL_FRAGMENT],
    );
}

#[test]
fn fresnel_glsl_has_every_statement_of_the_rust_form() {
    assert_statements_in(
        include_str!("../src/fresnel.rs"),
        &[fresnel::GLSL_VERTEX, fresnel::GLSL_FRAGMENT],
    );
}

#[test]
fn chromatic_glsl_parameters_are_the_rust_defaults() {
    let d = Chromatic::default();
    let expected = [
        ("EtaR", d.eta_r),
        ("EtaG", d.eta_g),
        ("EtaB", d.eta_b),
        ("FresnelPower", d.fresnel_power),
    ];
    let found = float_uniforms(chromatic::GLSL_VERTEX);
    assert_eq!(found, expected.map(|(n, v)| (n.to_string(), v)).to_vec());
}

#[test]
fn fresnel_glsl_parameters_are_the_rust_defaults() {
    let d = Fresnel::default();
    let expected = [("Eta", d.eta), ("FresnelPower", d.fresnel_power)];
    let found = float_uniforms(fresnel::GLSL_VERTEX);
    assert_eq!(found, expected.map(|(n, v)| (n.to_string(), v)).to_vec());
}

#[test]
fn the_glsl_reads_the_slide_matrices_and_attributes() {
    for glsl in [chromatic::GLSL_VERTEX, fresnel::GLSL_VERTEX] {
        for decl in [
            "#version 140",
            "in vec4 MCVertex;",
            "in vec3 MCNormal;",
            "uniform mat4 MVMatrix;",
            "uniform mat4 MVPMatrix;",
            "uniform mat3 NormalMatrix;",
            "uniform mat4 TextureMatrix;",
            "gl_Position = MVPMatrix * MCVertex;",
        ] {
            assert!(glsl.contains(decl), "missing `{decl}`");
        }
    }
    for glsl in [chromatic::GLSL_FRAGMENT, fresnel::GLSL_FRAGMENT] {
        assert!(glsl.contains("uniform samplerCube Cubemap;"));
    }
}
