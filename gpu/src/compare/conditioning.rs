//! The conditioning of an explained pixel: how far the CPU's own pixel moves when every
//! vertex's varyings move one ulp, which tells a difference that the vertex stage's rounding
//! decides from one a later stage makes (docs/oracle.md, "Explained pixels").

use prism_oracle::Rgba8Image;
use prism_scene::render::PreparedScene;

use super::PixelExplanation;

/// `p` with every draw's vertex outputs moved `ulps` ulps ([`State::varyings_ulps`]).
///
/// [`State::varyings_ulps`]: prism::state::State::varyings_ulps
pub(super) fn with_varyings_ulps(p: &PreparedScene, ulps: i32) -> PreparedScene {
    let mut p = p.clone();
    for state in p.states_mut() {
        state.varyings_ulps = ulps;
    }
    p
}

/// The largest channel difference between `image`'s pixel at `(x, y)` (top row first) and
/// `rgba`.
pub(super) fn steps_apart(image: &Rgba8Image, (x, y): (u32, u32), rgba: [u8; 4]) -> u8 {
    let i = ((y * image.width + x) * 4) as usize;
    image.data.get(i..i + 4).map_or(u8::MAX, |p| channel_steps(p, rgba))
}

/// The largest of the channels' differences between `a` and `b`.
fn channel_steps(a: &[u8], b: [u8; 4]) -> u8 {
    a.iter().zip(b).map(|(&a, b)| a.abs_diff(b)).max().unwrap_or(0)
}

impl PixelExplanation {
    /// The conditioning in words: how far the vertex stage's last bit moves this pixel, and
    /// whether that is as far as half the two sides' difference (then the drivers' rounding of
    /// the vertex shader decides the pixel, whatever the later stages do).
    pub fn conditioning_text(&self) -> String {
        let [up, down] = self.conditioning;
        let apart = channel_steps(&self.cpu, self.gpu);
        let moved = up.max(down);
        let verdict = if moved == 0 {
            "well conditioned: the difference is not the vertex stage's last bit"
        } else if 2 * u32::from(moved) >= u32::from(apart) {
            "ill-conditioned: the vertex stage's last bit, which drivers round their own way, moves it as far as half the difference"
        } else {
            "the vertex stage's last bit moves it less than half the difference"
        };
        let steps = |n: u8| {
            if n == 1 {
                "1 step".to_string()
            } else {
                format!("{n} steps")
            }
        };
        format!(
            "conditioning: every vertex's varyings one ulp up move it {}, one down {}: {verdict}",
            steps(up),
            steps(down)
        )
    }
}
