//! The convergence figure: one line per algorithm with every iteration, bands, axis labels.

#[path = "plots_support/mod.rs"]
mod support;

use eyrie::plots::{ConvergenceCurve, convergence_svg, plan_curve};
use support::{plan_result, polylines, straight, texts};

/// A decaying curve from `from` to `to` over `n` iterations, by hand.
fn decay(from: f64, to: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| to + (from - to) * (-(i as f64) / 5.0).exp()).collect()
}

#[test]
fn a_plan_draws_one_line_with_a_point_per_iteration() {
    let result =
        plan_result(straight([0.0; 3], [1.0; 3], 3), straight([0.0; 3], [1.0; 3], 3), decay(900.0, 850.0, 137), None);
    let svg = convergence_svg("plan", &[plan_curve(&result)]).expect("drawn");
    let lines = polylines(&svg);
    assert_eq!(lines.iter().filter(|l| l.points.len() == 137).count(), 1);
    let t = texts(&svg);
    assert!(t.iter().any(|s| s == "iteration"), "{t:?}");
    assert!(t.iter().any(|s| s == "best objective (mm)"), "{t:?}");
    assert!(t.iter().any(|s| s.starts_with("IGEO: final ") && s.ends_with(" mm")), "{t:?}");
}

#[test]
fn a_bench_overlays_every_algorithm_with_a_band_and_goes_logarithmic_over_a_wide_range() {
    let names = ["IGEO", "GEO", "DE"];
    let curves: Vec<ConvergenceCurve> = names
        .iter()
        .enumerate()
        .map(|(k, name)| {
            let mean = decay(90_000.0, 850.0 + 10.0 * k as f64, 60);
            let best = mean.iter().map(|v| v * 0.95).collect();
            let worst = mean.iter().map(|v| v * 1.05).collect();
            ConvergenceCurve { label: format!("{name} (mean of 4 runs)"), mean, band: Some((best, worst)) }
        })
        .collect();
    let svg = convergence_svg("bench", &curves).expect("drawn");
    assert_eq!(polylines(&svg).iter().filter(|l| l.points.len() == 60).count(), 3);
    let doc = roxmltree::Document::parse(&svg).expect("xml");
    let bands = doc
        .descendants()
        .filter(|n| n.has_tag_name("polygon"))
        .filter(|n| n.attribute("points").unwrap_or_default().split_whitespace().count() == 120)
        .count();
    assert_eq!(bands, 3, "one band of 2 × 60 vertices per algorithm");
    let t = texts(&svg);
    assert!(t.iter().any(|s| s == "best objective (mm, log scale)"), "{t:?}");
    for name in names {
        assert!(t.iter().any(|s| s.starts_with(&format!("{name} (mean of 4 runs): final "))), "{name}: {t:?}");
    }
}

#[test]
fn a_real_bench_gives_one_figure_per_scenario_with_a_line_and_band_per_algorithm() {
    use eyrie::benchmark::{BenchSpec, run_bench};
    use eyrie::optimize::Algorithm;
    let spec = BenchSpec {
        scenarios: vec!["paper/one".to_owned(), "paper/two".to_owned()],
        algorithms: vec![Algorithm::De, Algorithm::Pso],
        runs: 2,
        population: 10,
        iterations: 15,
        ..BenchSpec::default()
    };
    let report = run_bench(&spec, None, &|_| {}).expect("bench runs");
    let dir = std::env::temp_dir().join(format!("eyrie-plots-{}", std::process::id()));
    let written = eyrie::plots::write_bench_plots(&dir, &report).expect("written");
    let names: Vec<String> =
        written.iter().filter_map(|p| p.file_name()).map(|n| n.to_string_lossy().into_owned()).collect();
    assert_eq!(names, ["convergence-paper-one.svg", "convergence-paper-two.svg"]);
    for (path, cell) in written.iter().zip(report.curves.chunks(2)) {
        let svg = std::fs::read_to_string(path).expect("read");
        let n = cell[0].mean.len();
        assert!(n >= 15, "a curve per iteration, got {n}");
        assert_eq!(polylines(&svg).iter().filter(|l| l.points.len() == n).count(), 2, "{}", path.display());
        let t = texts(&svg);
        assert!(t.iter().any(|s| s.starts_with("DE (mean of 2 runs): final ")), "{t:?}");
        assert!(t.iter().any(|s| s.starts_with("PSO (mean of 2 runs): final ")), "{t:?}");
    }
    std::fs::remove_dir_all(&dir).ok();
}
