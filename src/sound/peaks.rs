//! The waveform's summary: the lowest and highest sample of each block, at block sizes that
//! grow 16-fold per level, so any span of the sound is summarised for a pixel column from a
//! few dozen blocks. Drawing a 10-minute sound across a 1,000-pixel lane reads about 40,000
//! pairs, not 29 million samples.

/// Samples per block at level 0; each level above has `FAN_IN` times as many.
const BASE_BLOCK: usize = 64;
const FAN_IN: usize = 16;

/// Min/max pairs of the sound mixed to one channel.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Peaks {
    /// `levels[k][i]`: min and max of sample frames `i·B·16^k ..` for `B = BASE_BLOCK`.
    levels: Vec<Vec<(i16, i16)>>,
    frames: usize,
}

impl Peaks {
    /// Summarises interleaved `samples` of `channels` channels.
    pub fn new(samples: &[i16], channels: usize) -> Peaks {
        let channels = channels.max(1);
        let frames = samples.len() / channels;
        let base: Vec<(i16, i16)> = samples
            .chunks(BASE_BLOCK * channels)
            .map(|block| {
                block.iter().fold((i16::MAX, i16::MIN), |(low, high), &s| {
                    (low.min(s), high.max(s))
                })
            })
            .collect();
        let mut levels = vec![base];
        while levels.last().is_some_and(|level| level.len() > FAN_IN) {
            let next = levels[levels.len() - 1]
                .chunks(FAN_IN)
                .map(|blocks| merge(blocks.iter().copied()))
                .collect();
            levels.push(next);
        }
        Peaks { levels, frames }
    }

    /// For each of `columns` equal spans of sample frames `start..end` (fractional, any
    /// range: outside the sound is silence), the lowest and highest value in -1..=1.
    pub fn columns(&self, start: f64, end: f64, columns: usize) -> Vec<(f32, f32)> {
        let width = (end - start) / columns.max(1) as f64;
        (0..columns)
            .map(|column| {
                let from = start + column as f64 * width;
                let (low, high) = self.span(from, from + width);
                (f32::from(low) / 32768.0, f32::from(high) / 32768.0)
            })
            .collect()
    }

    /// Min and max over sample frames `from..to`, from the coarsest level whose blocks fit
    /// the span at least twice (so the span's ends are off by less than half of it).
    fn span(&self, from: f64, to: f64) -> (i16, i16) {
        let from = from.max(0.0);
        let to = to.min(self.frames as f64);
        if self.levels.is_empty() || to <= from {
            return (0, 0);
        }
        let mut level = 0;
        let mut block = BASE_BLOCK as f64;
        while level + 1 < self.levels.len() && block * FAN_IN as f64 * 2.0 <= to - from {
            level += 1;
            block *= FAN_IN as f64;
        }
        let pairs = &self.levels[level];
        let first = (from / block).floor() as usize;
        let last = ((to / block).ceil() as usize).clamp(first + 1, pairs.len());
        merge(pairs[first.min(pairs.len() - 1)..last].iter().copied())
    }
}

fn merge(pairs: impl Iterator<Item = (i16, i16)>) -> (i16, i16) {
    pairs.fold((i16::MAX, i16::MIN), |(low, high), (l, h)| {
        (low.min(l), high.max(h))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_show_where_the_loud_part_is() {
        // 10 columns of 1,024 samples: silence, then a burst at half scale in the 5th and 6th.
        let burst = 4 * 1024..6 * 1024;
        let samples: Vec<i16> = (0..10 * 1024)
            .map(|i| match (burst.contains(&i), i % 2) {
                (true, 0) => 16_384,
                (true, _) => -16_384,
                (false, _) => 0,
            })
            .collect();
        let peaks = Peaks::new(&samples, 1);
        let columns = peaks.columns(0.0, samples.len() as f64, 10);
        for (i, &(low, high)) in columns.iter().enumerate() {
            let loud = i == 4 || i == 5;
            assert_eq!(high, if loud { 0.5 } else { 0.0 }, "column {i}");
            assert_eq!(low, if loud { -0.5 } else { 0.0 }, "column {i}");
        }
        // One column over all of it reads a coarser level and finds the same.
        assert_eq!(
            peaks.columns(0.0, samples.len() as f64, 1),
            vec![(-0.5, 0.5)]
        );
        // Past the end is silence.
        assert_eq!(peaks.columns(20_000.0, 30_000.0, 2), vec![(0.0, 0.0); 2]);
    }

    #[test]
    fn stereo_is_summarised_over_both_channels() {
        let peaks = Peaks::new(&[0, 100, -200, 0], 2);
        assert_eq!(
            peaks.columns(0.0, 2.0, 1),
            vec![(-200.0 / 32768.0, 100.0 / 32768.0)]
        );
    }
}
