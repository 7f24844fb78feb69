//! Where a launch's time goes, for `KINEMA_REPORT_STARTUP=1`: each step's end since launch,
//! printed once the first frame with the motion is on screen. The file parses on a loading
//! thread while the window and GPU start, so its line says when it arrived.

use std::time::{Duration, Instant};

pub struct Startup {
    launched: Instant,
    /// Each step and when it ended, in the order they ended.
    marks: Vec<(&'static str, Duration)>,
    reported: bool,
    enabled: bool,
}

impl Startup {
    pub fn new(launched: Instant) -> Startup {
        Startup {
            launched,
            marks: Vec::new(),
            reported: false,
            enabled: std::env::var_os("KINEMA_REPORT_STARTUP").is_some(),
        }
    }

    /// `step` has just ended (once: a step seen again, a second window, is not recorded).
    pub fn mark(&mut self, step: &'static str) {
        if !self.reported && !self.marks.iter().any(|(name, _)| *name == step) {
            self.marks.push((step, self.launched.elapsed()));
        }
    }

    /// The first frame with the motion was presented: prints the steps (when asked to),
    /// each with its end and its own length after the step before, then the total.
    pub fn first_frame(&mut self) {
        if self.reported {
            return;
        }
        self.mark("first frame presented");
        self.reported = true;
        if !self.enabled {
            return;
        }
        let mut before = Duration::ZERO;
        for (step, at) in &self.marks {
            eprintln!(
                "kinema: startup {:>7.1} ms  (+{:>6.1})  {step}",
                at.as_secs_f64() * 1e3,
                at.saturating_sub(before).as_secs_f64() * 1e3
            );
            before = before.max(*at);
        }
        eprintln!(
            "kinema: first frame {:.0} ms after launch",
            before.as_secs_f64() * 1e3
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_kept_once_in_the_order_they_ended_until_the_first_frame() {
        let mut startup = Startup::new(Instant::now());
        startup.mark("window");
        startup.mark("gpu");
        startup.mark("window");
        startup.first_frame();
        startup.mark("later");
        let names: Vec<&str> = startup.marks.iter().map(|(name, _)| *name).collect();
        assert_eq!(names, ["window", "gpu", "first frame presented"]);
        assert!(startup.marks.windows(2).all(|pair| pair[0].1 <= pair[1].1));
    }
}
