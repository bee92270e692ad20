//! The parsers of the options' values: numbers, lists, sizes and flags, each refusing what the
//! option cannot take with a message that says what it takes.

use glam::{Vec3, Vec4};

use prism_scene::check_size;

/// A finite number.
pub(crate) fn parse_f32(s: &str) -> Result<f32, String> {
    let v: f32 = s.trim().parse().map_err(|_| format!("{s:?} is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("{s} is not finite"))
    }
}

/// Exactly `N` comma-separated finite numbers; `what` names the form in the message.
pub(crate) fn parse_list<const N: usize>(s: &str, what: &str) -> Result<[f32; N], String> {
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != N {
        return Err(format!(
            "expected {N} comma-separated numbers ({what}), got {}",
            parts.len()
        ));
    }
    let mut out = [0.0; N];
    for (o, p) in out.iter_mut().zip(parts) {
        *o = parse_f32(p)?;
    }
    Ok(out)
}

/// `X,Y,Z`.
pub fn parse_vec3(s: &str) -> Result<Vec3, String> {
    parse_list::<3>(s, "X,Y,Z").map(Vec3::from)
}

/// `R,G,B,A`, each 0 to 1.
pub fn parse_vec4(s: &str) -> Result<Vec4, String> {
    let v = parse_list::<4>(s, "R,G,B,A")?;
    if v.iter().any(|c| !(0.0..=1.0).contains(c)) {
        return Err("each component must be 0 to 1".into());
    }
    Ok(Vec4::from(v))
}

/// `R,G,B`, each eta above 0.
pub(crate) fn parse_eta_rgb(s: &str) -> Result<[f32; 3], String> {
    let v = parse_list::<3>(s, "R,G,B")?;
    if v.iter().any(|e| *e <= 0.0) {
        return Err("each eta must be above 0".into());
    }
    Ok(v)
}

/// `WxH`, each side 1 to 16384.
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("{s:?} is not WxH (say 512x512)"))?;
    let side = |v: &str| {
        v.trim()
            .parse::<u32>()
            .map_err(|_| format!("{v:?} is not a whole number of pixels"))
    };
    let (w, h) = (side(w)?, side(h)?);
    check_size(w, h)?;
    Ok((w, h))
}

/// Degrees, between 0 and 180 (exclusive).
pub(crate) fn parse_fovy(s: &str) -> Result<f32, String> {
    let v = parse_f32(s)?;
    if v > 0.0 && v < 180.0 {
        Ok(v)
    } else {
        Err(format!("{v} must be between 0 and 180 degrees"))
    }
}

/// A number above 0.
pub(crate) fn parse_positive(s: &str) -> Result<f32, String> {
    let v = parse_f32(s)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(format!("{v} must be above 0"))
    }
}

/// A number of 0 or more.
pub(crate) fn parse_non_negative(s: &str) -> Result<f32, String> {
    let v = parse_f32(s)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        Err(format!("{v} must not be negative"))
    }
}

/// `true`/`false`, `yes`/`no`, `on`/`off`, `1`/`0`.
pub(crate) fn parse_bool(s: &str) -> Result<bool, String> {
    match s.to_ascii_lowercase().as_str() {
        "true" | "yes" | "on" | "1" => Ok(true),
        "false" | "no" | "off" | "0" => Ok(false),
        _ => Err(format!("{s:?} is not true or false")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_parse() {
        assert_eq!(parse_size("640x480"), Ok((640, 480)));
        assert!(parse_size("0x5").is_err());
        assert!(parse_size("20000x5").unwrap_err().contains("16384"));
        assert_eq!(parse_vec3("1,-2,3.5"), Ok(Vec3::new(1.0, -2.0, 3.5)));
        assert!(parse_vec3("1,2").is_err());
        assert!(parse_vec3("1,nan,2").is_err());
        assert!(parse_vec4("1,1,1,2").is_err());
        assert_eq!(parse_bool("off"), Ok(false));
    }
}
