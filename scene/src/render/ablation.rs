//! Ablations: prism's skips turned off one at a time, for `prism bench --ablate`. Each skip
//! leaves out work that a scene does not need; turned off, the frame does that work anyway and
//! draws the same image (tested), so the time it adds is what the skip saves.

use prism::state::{BlendState, State};

use super::{PreparedScene, RenderOptions};

/// One of prism's skips, turned off.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Ablation {
    /// Single-channel cube-map lookups filter the whole texel and take the channel.
    ChannelLookups,
    /// The depth test runs after the fragment shader (`State::early_z` off), so hidden
    /// fragments are shaded too.
    EarlyZ,
    /// Draws without blending are blended with `ONE, ZERO` ([`BlendState::REPLACE`]).
    Blending,
    /// The frame keeps a coverage buffer (each pixel's object and primitive).
    CoverageIds,
    /// The sky box is drawn first, under opaque objects, not after them.
    SkyLast,
}

impl Ablation {
    /// Every ablation.
    pub const ALL: [Ablation; 5] = [
        Ablation::ChannelLookups,
        Ablation::EarlyZ,
        Ablation::Blending,
        Ablation::CoverageIds,
        Ablation::SkyLast,
    ];

    /// The name `--ablate` takes.
    pub fn name(self) -> &'static str {
        match self {
            Ablation::ChannelLookups => "channel-lookups",
            Ablation::EarlyZ => "early-z",
            Ablation::Blending => "blending",
            Ablation::CoverageIds => "coverage-ids",
            Ablation::SkyLast => "sky-last",
        }
    }

    /// The ablation named `name`, or a message listing the names.
    pub fn parse(name: &str) -> Result<Ablation, String> {
        Ablation::ALL.into_iter().find(|a| a.name() == name).ok_or_else(|| {
            let known: Vec<&str> = Ablation::ALL.iter().map(|a| a.name()).collect();
            format!("unknown skip {name:?} (known: {})", known.join(", "))
        })
    }

    /// Turns this skip off in the scene's draws or in the frame's options.
    pub fn apply(self, p: &mut PreparedScene, options: &mut RenderOptions) {
        let states = |p: &mut PreparedScene, f: &dyn Fn(&mut State)| {
            p.objects.iter_mut().for_each(|o| f(&mut o.state));
            p.sky.iter_mut().for_each(|s| f(&mut s.state));
        };
        match self {
            Ablation::ChannelLookups => options.whole_texel_lookups = true,
            Ablation::CoverageIds => options.coverage = true,
            Ablation::SkyLast => options.sky_first = true,
            Ablation::EarlyZ => states(p, &|s| s.early_z = false),
            Ablation::Blending => states(p, &|s| s.blend = s.blend.or(Some(BlendState::REPLACE))),
        }
    }
}
