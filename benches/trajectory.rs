//! Jerk-limited timing and sampling on the controller's clock: a straight 6-joint move and a
//! 4-waypoint path, timed and sampled every 2 ms (UR e-Series `servoj`), and the CSV export.

use criterion::{Criterion, criterion_group, criterion_main};
use eyrie::motion::delivery::export::to_csv;
use eyrie::motion::timing::time_path_jerk;

fn names() -> Vec<String> {
    (1..=6).map(|i| format!("joint_{i}")).collect()
}

fn jerk_timing(c: &mut Criterion) {
    let (v, a, j) = ([3.0; 6], [10.0; 6], [60.0; 6]);
    let straight = vec![vec![0.0; 6], vec![1.2, -0.8, 0.9, 0.4, -1.0, 0.6]];
    let corners = vec![
        vec![0.0; 6],
        vec![0.6, -0.4, 0.5, 0.0, 0.2, 0.0],
        vec![1.0, -0.2, 0.1, 0.3, 0.4, -0.3],
        vec![1.5, 0.3, -0.2, 0.3, 0.9, -0.6],
    ];
    let mut group = c.benchmark_group("jerk_timing");
    for (name, path) in [("straight", &straight), ("four_waypoints", &corners)] {
        group.bench_function(format!("{name}_time_and_sample_2ms"), |b| {
            b.iter(|| {
                let timed = time_path_jerk(path, &v, &a, &j, 1.0, 1.0, 0.002, 100_000).expect("timed");
                timed.sampled(names(), 0.002, 100_000)
            })
        });
    }
    let timed = time_path_jerk(&corners, &v, &a, &j, 1.0, 1.0, 0.002, 100_000).expect("timed");
    let (trajectory, _) = timed.sampled(names(), 0.002, 100_000);
    group.bench_function("four_waypoints_csv", |b| b.iter(|| to_csv(&trajectory)));
    group.finish();
}

criterion_group!(benches, jerk_timing);
criterion_main!(benches);
