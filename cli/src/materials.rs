//! `prism materials`: the index table of the lecture's materials, with the critical angle from
//! each material into air and the normal-incidence reflectance against air.

use std::fmt::Write as _;

use prism_shaders::materials::{AIR, MATERIALS};
use prism_shaders::optics::{critical_angle, normal_incidence_reflectance};

/// The index table with critical angles (from the material into air) and the normal-incidence
/// reflectance against air.
pub fn materials_table() -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "{:<20} {:>8} {:>12} {:>16} {:>14}",
        "material", "n", "eta (air/n)", "critical angle", "R0 vs air"
    );
    for m in MATERIALS {
        let critical = match critical_angle(m.index, AIR.index) {
            Some(a) => format!("{:.2}°", a.to_degrees()),
            None => "none".to_string(),
        };
        let r0 = normal_incidence_reflectance(AIR.index, m.index);
        let _ = writeln!(
            o,
            "{:<20} {:>8.4} {:>12.4} {:>16} {:>13.4}%",
            m.name,
            m.index,
            AIR.index / m.index,
            critical,
            r0 * 100.0
        );
    }
    let _ = writeln!(
        o,
        "\ncritical angle: light inside the material meeting air beyond it is totally reflected;"
    );
    let _ = writeln!(
        o,
        "\"none\" where the material is not denser than air. R0 = ((n_air - n)/(n_air + n))²."
    );
    o
}
