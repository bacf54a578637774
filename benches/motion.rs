//! Arm-mode planning time on the 8 built-in arm scenarios, default settings (IGEO, seed 0):
//! the whole `plan::execute` call, trajectory and verification included.

use criterion::{Criterion, criterion_group, criterion_main};
use eyrie::optimize::RunControl;
use eyrie::pipeline::{PlanRequest, execute};

fn arm_scenarios(c: &mut Criterion) {
    let mut group = c.benchmark_group("arm_plan");
    group.sample_size(20);
    for s in eyrie::scenarios::with_prefix("arm/") {
        let request = PlanRequest { scenario: Some(s.name.clone()), ..PlanRequest::default() };
        group.bench_function(s.name.trim_start_matches("arm/"), |b| {
            b.iter(|| execute(&request, &mut RunControl::none()).expect("solved"))
        });
    }
    group.finish();
}

criterion_group!(benches, arm_scenarios);
criterion_main!(benches);
