//! Progress of a long run on stderr: a bar (phase, period, current µ, ETA) when stderr is a
//! terminal, a plain line per sliding period when it is not (log files of sweeps and SLURM
//! tasks), nothing with `-q` or `--log-json`. Log lines written while a bar shows go through
//! [`LogWriter`], which lifts the bar out of their way.

use std::io::Write;
use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use fe_core::SlidingSample;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// How progress is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Nothing.
    Off,
    /// A line per period.
    Lines,
    /// An animated bar.
    Bar,
}

static MODE: AtomicU8 = AtomicU8::new(0);
static ACTIVE: Mutex<Option<ProgressBar>> = Mutex::new(None);

/// Sets how progress is shown for the rest of the process (the command line does, once).
pub fn set_mode(mode: Mode) {
    MODE.store(mode as u8, Ordering::Relaxed);
}

/// The mode set by [`set_mode`] (`Off` until then).
pub fn mode() -> Mode {
    match MODE.load(Ordering::Relaxed) {
        2 => Mode::Bar,
        1 => Mode::Lines,
        _ => Mode::Off,
    }
}

/// Progress of one slide: distance slid against an expected distance (the acceleration plus
/// the minimum number of periods; it grows when sliding needs more), the period and µ.
pub struct SlideProgress {
    bar: Option<ProgressBar>,
    lines: bool,
    period_um: f64,
    steady_from_um: f64,
    expected_um: f64,
    started: Instant,
    last_period: i64,
    /// The previous step's slide and µ, and ∫ µ ds over the current period.
    previous: Option<(f64, f64)>,
    period_integral: f64,
}

impl SlideProgress {
    /// Progress of a slide that reaches steady sliding at `steady_from_um` and is expected to
    /// take `expected_um` in all, with periods of `period_um`; per the process's [`mode`].
    pub fn new(period_um: f64, steady_from_um: f64, expected_um: f64) -> Self {
        let mode = mode();
        let bar = (mode == Mode::Bar).then(|| {
            let bar = ProgressBar::with_draw_target(Some(micro(expected_um)), ProgressDrawTarget::stderr());
            let style = ProgressStyle::with_template("{prefix} [{bar:20}] {msg} {elapsed}, ETA {eta}")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> ");
            bar.set_style(style);
            bar.set_prefix("sliding");
            bar.enable_steady_tick(Duration::from_millis(200));
            if let Ok(mut a) = ACTIVE.lock() {
                *a = Some(bar.clone());
            }
            bar
        });
        Self {
            bar,
            lines: mode == Mode::Lines,
            period_um,
            steady_from_um,
            expected_um,
            started: Instant::now(),
            last_period: -1,
            previous: None,
            period_integral: 0.0,
        }
    }

    /// After an accepted step with record `sample`.
    pub fn step(&mut self, sample: &SlidingSample) {
        let mu = if sample.force_y != 0.0 {
            -sample.force_x / sample.force_y
        } else {
            0.0
        };
        let (phase, period) = if sample.slide_um < self.steady_from_um - 1e-9 {
            ("accelerating".to_string(), -1)
        } else {
            let k = ((sample.slide_um - self.steady_from_um) / self.period_um + 1e-9).floor() as i64;
            (format!("period {}", k + 1), k)
        };
        if let Some(bar) = &self.bar {
            if sample.slide_um > self.expected_um {
                self.expected_um = sample.slide_um + self.period_um;
                bar.set_length(micro(self.expected_um));
            }
            bar.set_position(micro(sample.slide_um));
            bar.set_message(format!("{phase}, µ now {mu:.4}, {:.0} µm", sample.slide_um));
        }
        if let Some((slide, previous_mu)) = self.previous {
            if slide >= self.steady_from_um - 1e-9 {
                self.period_integral += 0.5 * (previous_mu + mu) * (sample.slide_um - slide);
            }
        }
        self.previous = Some((sample.slide_um, mu));
        let ended = ((sample.slide_um - self.steady_from_um) / self.period_um + 1e-9).floor() as i64;
        if ended > self.last_period.max(0) && sample.slide_um >= self.steady_from_um {
            // A period has just been completed: its mean µ, as µ_force averages it.
            if self.lines {
                eprintln!(
                    "progress  sliding: period {ended} done, mean µ {:.5}, slid {:.1} µm, {:.1} s",
                    self.period_integral / self.period_um,
                    sample.slide_um,
                    self.started.elapsed().as_secs_f64()
                );
            }
            self.period_integral = 0.0;
        }
        self.last_period = self.last_period.max(period).max(ended);
    }
}

impl Drop for SlideProgress {
    fn drop(&mut self) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
            if let Ok(mut a) = ACTIVE.lock() {
                *a = None;
            }
        }
    }
}

/// Progress units: nanometres of slide.
fn micro(um: f64) -> u64 {
    (um.max(0.0) * 1e3) as u64
}

/// A one-line progress message outside a slide (indentation done, steady-state iteration),
/// shown in [`Mode::Lines`] and [`Mode::Bar`].
pub fn note(message: &str) {
    if mode() != Mode::Off {
        let _ = LogWriter.write_all(format!("progress  {message}\n").as_bytes());
    }
}

/// stderr for log lines, written around the progress bar when one shows.
#[derive(Debug, Clone, Copy, Default)]
pub struct LogWriter;

impl Write for LogWriter {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let bar = ACTIVE.lock().ok().and_then(|a| a.clone());
        match bar {
            Some(bar) => bar.suspend(|| std::io::stderr().write_all(buf)).map(|()| buf.len()),
            None => std::io::stderr().write_all(buf).map(|()| buf.len()),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        std::io::stderr().flush()
    }
}

impl<'a> tracing_subscriber::fmt::MakeWriter<'a> for LogWriter {
    type Writer = LogWriter;
    fn make_writer(&'a self) -> Self::Writer {
        LogWriter
    }
}
