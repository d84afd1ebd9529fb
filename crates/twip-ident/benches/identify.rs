//! Identification of a 60 s, 200 Hz closed-loop log (issue 15's speed target: under 2 s): the
//! independent paper-robot log `tools/identify/logs/paper_noisy.csv` (encoder 2048 counts/rev,
//! tilt noise and bias, gyro noise, 2-sample delay, friction), parsing included, on the
//! machine's cores (rayon).
//!
//! Run with `cargo bench -p twip-ident --bench identify`.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;
use twip_ident::{ExperimentLog, Options, identify};

const LOG: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tools/identify/logs/paper_noisy.csv");

fn bench(c: &mut Criterion) {
    let text = std::fs::read_to_string(LOG).expect("tools/identify/logs/paper_noisy.csv");
    let mut g = c.benchmark_group("identify");
    g.sample_size(10).measurement_time(Duration::from_secs(30)).warm_up_time(Duration::from_secs(2));
    g.bench_function("paper_noisy_60s_200Hz", |b| {
        b.iter(|| {
            let log = ExperimentLog::parse(black_box(&text)).expect("valid log");
            identify(&log, &Options::new(0.03)).expect("identifiable")
        });
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
