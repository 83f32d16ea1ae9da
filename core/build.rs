//! Generates the `f32` blade-element force table (`force_table.rs` in
//! `OUT_DIR`) from the exact Dickinson-Lehmann-Sane fits, in `f64` with
//! `libm` (the same bits on every build host). See `aerodynamics` for the
//! form tabulated and `fastmath::ForceTable` for its layout.

use std::fmt::Write as _;

/// Segments per half of the table (`along >= 0`, `along < 0`).
const SEGMENTS_PER_HALF: usize = 32;

/// `u = q * POSITION_SCALE`: just below `SEGMENTS_PER_HALF`, so that `q = 1`
/// falls in the last segment (exact in `f32` and `f64`).
const POSITION_SCALE: f64 = SEGMENTS_PER_HALF as f64 - 1.0 / 262_144.0;

/// `(C_L, C_D)` and their derivatives in `alpha` (rad).
fn coefficients(alpha: f64) -> [f64; 4] {
    let lift_arg = 2.13 * alpha - 7.20f64.to_radians();
    let drag_arg = 2.04 * alpha - 9.82f64.to_radians();
    [
        0.225 + 1.58 * libm::sin(lift_arg),
        1.92 - 1.55 * libm::cos(drag_arg),
        1.58 * 2.13 * libm::cos(lift_arg),
        1.55 * 2.04 * libm::sin(drag_arg),
    ]
}

/// `(H_c, H_p)` at pseudo-angle `q` and their derivatives in `q`, for the
/// half with `along >= 0` (`mirrored = false`) or `along < 0`.
///
/// With `s = |along| + |across|` and `q = |across| / s`, the element's force
/// is `A s^2 (H_c, sign(across) H_p)` where `H = G(alpha) (q^2 + (1 - q)^2)`
/// (since `|v|^2 = s^2 (q^2 + (1-q)^2)`), `G_c = C_L sin a - C_D cos a`,
/// `G_p = C_L cos a + C_D sin a`, `alpha = atan2(q, 1 - q)` or its mirror
/// `pi - atan2(q, 1 - q)`.
fn scaled_forces(q: f64, mirrored: bool) -> [f64; 4] {
    let base = libm::atan2(q, 1.0 - q);
    let (alpha, direction) = if mirrored {
        (core::f64::consts::PI - base, -1.0)
    } else {
        (base, 1.0)
    };
    let weight = q * q + (1.0 - q) * (1.0 - q);
    let weight_rate = 4.0 * q - 2.0;
    let alpha_rate = direction / weight;
    let [lift, drag, lift_rate, drag_rate] = coefficients(alpha);
    let (sin_a, cos_a) = (libm::sin(alpha), libm::cos(alpha));
    let chord = lift * sin_a - drag * cos_a;
    let normal = lift * cos_a + drag * sin_a;
    let chord_rate = lift_rate * sin_a + lift * cos_a - drag_rate * cos_a + drag * sin_a;
    let normal_rate = lift_rate * cos_a - lift * sin_a + drag_rate * sin_a + drag * cos_a;
    [
        chord * weight,
        normal * weight,
        chord_rate * alpha_rate * weight + chord * weight_rate,
        normal_rate * alpha_rate * weight + normal * weight_rate,
    ]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    println!("cargo:rerun-if-changed=build.rs");
    // Knot j of a half at q = j / POSITION_SCALE (u = j).
    let width = 1.0 / POSITION_SCALE;
    let mut rows = String::new();
    for mirrored in [false, true] {
        for segment in 0..SEGMENTS_PER_HALF {
            let [c0, p0, c0_rate, p0_rate] = scaled_forces(segment as f64 * width, mirrored);
            let [c1, p1, c1_rate, p1_rate] = scaled_forces((segment + 1) as f64 * width, mirrored);
            let mut row = Vec::new();
            // Cubic Hermite on x in [0, 1] from the values and slopes at both
            // knots (C1 across knots); a slope in x is the slope in q times
            // the segment's width in q.
            for (y0, y1, m0, m1) in [
                (c0, c1, c0_rate * width, c1_rate * width),
                (p0, p1, p0_rate * width, p1_rate * width),
            ] {
                row.extend([
                    y0,
                    m0,
                    3.0 * (y1 - y0) - 2.0 * m0 - m1,
                    2.0 * (y0 - y1) + m0 + m1,
                ]);
            }
            let values: Vec<String> = row.iter().map(|v| format!("{v:?}")).collect();
            writeln!(rows, "    [{}],", values.join(", "))?;
        }
    }
    let source = format!(
        "/// Segments per half of [`FORCE_TABLE_F64`] (`along >= 0`, `along < 0`).\n\
         pub const SEGMENTS_PER_HALF: usize = {SEGMENTS_PER_HALF};\n\
         /// The position `u = q FORCE_TABLE_SCALE` of the pseudo-angle `q` in segments.\n\
         pub const FORCE_TABLE_SCALE: f64 = {POSITION_SCALE:?};\n\
         /// Per segment, `H_c` then `H_p` as cubics in `x`, lowest degree first.\n\
         pub const FORCE_TABLE_F64: [[f64; 8]; {}] = [\n{rows}];\n",
        2 * SEGMENTS_PER_HALF
    );
    let out_dir = std::env::var_os("OUT_DIR").ok_or("OUT_DIR is not set")?;
    std::fs::write(
        std::path::PathBuf::from(out_dir).join("force_table.rs"),
        source,
    )?;
    Ok(())
}
