//! When a run writes a frame and a history row: every `output.interval` (default a twentieth of the end
//! time) and every `output.history_interval` (0: every step), continuing the schedules of the run a
//! restart continues.

use sph_prepost::case::schema::Case;

/// The next output and history times.
pub(super) struct Schedule {
    interval: f64,
    history_interval: f64,
    next_output: f64,
    next_history: f64,
}

impl Schedule {
    /// The schedules of `case` for a run that starts at time `t_start`.
    pub(super) fn new(case: &Case, t_start: f64) -> Self {
        let end_time = case.control.end_time;
        let interval = case.output.interval.unwrap_or(end_time / 20.0);
        let history_interval = case.output.history_interval;
        // the first time after t_start on the schedule of `every` (t_start itself for every step)
        let next_after = |every: f64| {
            if every > 0.0 {
                every * ((t_start / every) * (1.0 + 1e-12)).floor() + every
            } else {
                t_start
            }
        };
        Self {
            interval,
            history_interval,
            next_output: next_after(interval),
            next_history: next_after(history_interval),
        }
    }

    /// Whether a history row is due at time `t` (and the next one scheduled).
    pub(super) fn history_due(&mut self, t: f64) -> bool {
        if !(self.history_interval == 0.0 || t >= self.next_history) {
            return false;
        }
        while self.next_history <= t {
            self.next_history += self.history_interval.max(f64::MIN_POSITIVE);
            if self.history_interval == 0.0 {
                break;
            }
        }
        true
    }

    /// Whether a frame is due at time `t` before `end_time` (the last frame is written at the end).
    pub(super) fn output_due(&mut self, t: f64, end_time: f64) -> bool {
        if !(t >= self.next_output * (1.0 - 1e-12) && t < end_time * (1.0 - 1e-12)) {
            return false;
        }
        while self.next_output <= t * (1.0 + 1e-12) {
            self.next_output += self.interval;
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn case(end_time: f64, interval: Option<f64>, history_interval: f64) -> Case {
        let text = format!(
            r#"{{ "schema_version": 1, "control": {{ "idim": 1, "end_time": {end_time} }},
  "parts": [ {{ "id": 1, "geometry": {{ "box": {{ "min": [0], "max": [1], "spacing": 0.1 }} }},
    "material": {{ "model": "null", "ro": 1.0 }}, "eos": {{ "model": "ideal_gas", "gamma": 1.4 }} }} ],
  "output": {{ "history_interval": {history_interval} {} }} }}"#,
            interval.map_or(String::new(), |i| format!(", \"interval\": {i}"))
        );
        sph_prepost::case::parse_case(&text, std::path::Path::new("t.json")).expect("case")
    }

    /// Frames fall on the interval's multiples, each once, and a restart at t continues the same ones.
    #[test]
    fn frames_are_due_at_each_multiple_of_the_interval_once() {
        let c = case(1.0, Some(0.25), 0.0);
        let mut s = Schedule::new(&c, 0.0);
        let due: Vec<f64> = (1..=100)
            .map(|k| k as f64 * 0.01)
            .filter(|&t| s.output_due(t, 1.0))
            .collect();
        assert_eq!(due.len(), 3, "{due:?}");
        for (d, want) in due.iter().zip([0.25, 0.5, 0.75]) {
            assert!((d - want).abs() < 1e-9, "{due:?}");
        }
        let mut restarted = Schedule::new(&c, 0.5);
        assert!(!restarted.output_due(0.6, 1.0));
        assert!(restarted.output_due(0.75, 1.0));
        // no interval given: a twentieth of the end time
        let mut default = Schedule::new(&case(2.0, None, 0.0), 0.0);
        assert!(!default.output_due(0.09, 2.0));
        assert!(default.output_due(0.1, 2.0));
    }

    /// A history interval of 0 records every step; a positive one every interval.
    #[test]
    fn history_rows_follow_their_interval() {
        let mut every = Schedule::new(&case(1.0, None, 0.0), 0.0);
        assert!((1..=10).all(|k| every.history_due(k as f64 * 1e-3)));
        let mut s = Schedule::new(&case(1.0, None, 0.1), 0.0);
        let rows = (1..=100)
            .filter(|&k| s.history_due(k as f64 * 0.01))
            .count();
        assert_eq!(rows, 10);
    }
}
