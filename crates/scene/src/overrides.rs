//! What a command line may change in a loaded scene (`proof render`'s and `proof simulate`'s
//! options), checked by the rules that check the same values in a scene file.

use crate::{Encoding, Filter, Interpolation, Scene, ShadingChoice, MAX_FRAME_SAMPLES};
use crate::{MAX_SAMPLES, MAX_SIDE};

/// Changes to a scene; `None` / `false` leaves the scene's value.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Overrides {
    pub choice: Option<ShadingChoice>,
    /// Image width and height.
    pub size: Option<(u32, u32)>,
    /// Subsamples per pixel.
    pub samples: Option<u32>,
    pub filter: Option<Filter>,
    /// Write a linear 16-bit PNG.
    pub linear16: bool,
    /// Perspective-correct interpolation.
    pub perspective: bool,
    /// The number-format profile's name or file.
    pub profile: Option<String>,
}

/// An override the scene cannot take; says which value and the rule it breaks.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum OverrideError {
    #[error("size {0}x{1}: each side {2}")]
    Size(u32, u32, String),
    #[error("samples {0}: {1}")]
    Samples(u32, String),
    #[error("{0}")]
    Frame(String),
}

/// An image side: `[1, MAX_SIDE]`.
pub(crate) fn check_side(x: i64) -> Result<u32, String> {
    if (1..=MAX_SIDE as i64).contains(&x) {
        Ok(x as u32)
    } else {
        Err(format!("must lie in [1, {MAX_SIDE}]"))
    }
}

/// Subsamples per pixel: `[1, MAX_SAMPLES]`, the coverage mask's bits.
pub(crate) fn check_samples(x: i64) -> Result<u32, String> {
    if (1..=MAX_SAMPLES as i64).contains(&x) {
        Ok(x as u32)
    } else {
        Err(format!("must lie in [1, {MAX_SAMPLES}]"))
    }
}

/// A frame's subsamples, width × height × samples: at most `MAX_FRAME_SAMPLES`.
pub(crate) fn check_frame(width: u32, height: u32, samples: u32) -> Result<(), String> {
    if width as u64 * height as u64 * samples as u64 > MAX_FRAME_SAMPLES {
        return Err(format!("image {width}×{height} with {samples} subsamples exceeds {MAX_FRAME_SAMPLES} subsamples per frame"));
    }
    Ok(())
}

impl Scene {
    /// Apply `o`, each value checked as the scene file's would be; on an error the scene is
    /// unchanged.
    pub fn apply(&mut self, o: &Overrides) -> Result<(), OverrideError> {
        // 1. The image's size and samples, and the frame they make together.
        let (mut w, mut h) = (self.image.width, self.image.height);
        if let Some((sw, sh)) = o.size {
            let side = |x: u32| check_side(x as i64).map_err(|m| OverrideError::Size(sw, sh, m));
            (w, h) = (side(sw)?, side(sh)?);
        }
        let mut samples = self.image.samples;
        if let Some(n) = o.samples {
            samples = check_samples(n as i64).map_err(|m| OverrideError::Samples(n, m))?;
        }
        check_frame(w, h, samples).map_err(OverrideError::Frame)?;
        // 2. Everything else has no range to check.
        (self.image.width, self.image.height, self.image.samples) = (w, h, samples);
        if let Some(c) = o.choice {
            self.shading.choice = c;
        }
        if let Some(f) = o.filter {
            self.image.filter = f;
        }
        if o.linear16 {
            self.image.encoding = Encoding::Linear16;
        }
        if o.perspective {
            self.shading.interpolation = Interpolation::Perspective;
        }
        if let Some(p) = &o.profile {
            self.shading.profile = p.clone();
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overrides_are_checked_as_the_file_is() {
        let mut s = Scene::demo().unwrap();
        let before = s.image.clone();
        let e = s
            .apply(&Overrides {
                size: Some((0, 3)),
                ..Overrides::default()
            })
            .unwrap_err();
        assert_eq!(e.to_string(), "size 0x3: each side must lie in [1, 16384]");
        let e = s
            .apply(&Overrides {
                samples: Some(65),
                ..Overrides::default()
            })
            .unwrap_err();
        assert_eq!(e.to_string(), "samples 65: must lie in [1, 64]");
        let e = s
            .apply(&Overrides {
                size: Some((16384, 16384)),
                samples: Some(64),
                ..Overrides::default()
            })
            .unwrap_err();
        assert!(e.to_string().contains("subsamples per frame"), "{e}");
        assert_eq!(s.image, before, "a refused override changes nothing");
        s.apply(&Overrides {
            size: Some((4, 3)),
            samples: Some(1),
            choice: Some(ShadingChoice::Float),
            linear16: true,
            ..Overrides::default()
        })
        .unwrap();
        assert_eq!((s.image.width, s.image.height, s.image.samples), (4, 3, 1));
        assert_eq!(s.shading.choice, ShadingChoice::Float);
        assert_eq!(s.image.encoding, Encoding::Linear16);
    }
}
