//! A small throughput timer for `bench-summary` and `bench-growth`: the
//! median over batches of the time per call (the machine is shared and noisy,
//! so medians, not means). criterion does the careful version in `benches/`.

use std::time::{Duration, Instant};

/// The clock of the measurements: the calling thread's CPU time
/// (`CLOCK_THREAD_CPUTIME_ID`) on Linux, so that time spent descheduled while
/// other jobs share the machine's two cores is not counted (cache and SMT
/// contention still are); wall time elsewhere or with `MECHGEN_BENCH_WALL=1`.
pub fn now_ns() -> f64 {
    #[cfg(target_os = "linux")]
    {
        if std::env::var_os("MECHGEN_BENCH_WALL").is_none() {
            if let Some(t) = thread_cpu_ns() {
                return t;
            }
        }
    }
    use std::sync::OnceLock;
    static START: OnceLock<Instant> = OnceLock::new();
    START.get_or_init(Instant::now).elapsed().as_secs_f64() * 1e9
}

#[cfg(target_os = "linux")]
fn thread_cpu_ns() -> Option<f64> {
    #[repr(C)]
    struct Timespec {
        tv_sec: i64,
        tv_nsec: i64,
    }
    extern "C" {
        fn clock_gettime(clock: i32, ts: *mut Timespec) -> i32;
    }
    const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
    let mut ts = Timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes one timespec to the valid pointer given.
    let rc = unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    (rc == 0).then_some(ts.tv_sec as f64 * 1e9 + ts.tv_nsec as f64)
}

/// Batches per measurement.
pub const SAMPLES: usize = 15;

/// Median nanoseconds per call of a batched closure (`run(iters)` makes
/// `iters` calls), spending about `budget`: calibrate the batch size, then
/// [`SAMPLES`] batches.
pub fn median_batched(run: &mut dyn FnMut(u64), budget: Duration) -> f64 {
    batched(run, budget).median
}

/// Nanoseconds per call over [`SAMPLES`] batches: the median, and the
/// fastest batch (the least disturbed by other jobs on the machine, which
/// only ever add time).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Timing {
    pub median: f64,
    pub fastest: f64,
}

/// [`median_batched`] with the fastest batch too.
pub fn batched(run: &mut dyn FnMut(u64), budget: Duration) -> Timing {
    let batch_target = budget.as_secs_f64() * 1e9 / SAMPLES as f64;
    let mut iters: u64 = 1;
    loop {
        let t = now_ns();
        run(iters);
        let dt = now_ns() - t;
        if dt >= batch_target / 4.0 || iters >= 1 << 30 {
            iters = ((batch_target / (dt / iters as f64).max(1e-3)) as u64).max(1);
            break;
        }
        iters *= 4;
    }
    let mut samples = Vec::with_capacity(SAMPLES);
    for _ in 0..SAMPLES {
        let t = now_ns();
        run(iters);
        samples.push((now_ns() - t) / iters as f64);
    }
    let fastest = samples.iter().copied().fold(f64::INFINITY, f64::min);
    Timing {
        median: median(&mut samples),
        fastest,
    }
}

/// The median of a list (sorted in place).
pub fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Least-squares slope of log y against log x: the growth exponent.
pub fn loglog_slope(x: &[f64], y: &[f64]) -> f64 {
    let lx: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = y.iter().map(|v| v.ln()).collect();
    let n = lx.len() as f64;
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let sxy: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = lx.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

/// The time budget of one measurement: `MECHGEN_BENCH_MS` milliseconds, or
/// `default_ms`.
pub fn budget(default_ms: u64) -> Duration {
    let ms = std::env::var("MECHGEN_BENCH_MS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default_ms);
    Duration::from_millis(ms)
}

/// `v` milliseconds.
pub fn ms(v: u64) -> Duration {
    Duration::from_millis(v)
}

#[cfg(test)]
mod tests {
    #[test]
    fn slope_of_a_power_law() {
        let x = [2.0, 4.0, 8.0, 16.0];
        let y: Vec<f64> = x.iter().map(|v: &f64| 3.0 * v.powf(1.5)).collect();
        assert!((super::loglog_slope(&x, &y) - 1.5).abs() < 1e-12);
    }

    #[test]
    fn median_of_odd_and_even() {
        assert_eq!(super::median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(super::median(&mut [4.0, 1.0, 2.0, 3.0]), 2.5);
    }
}
