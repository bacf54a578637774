//! Table 2 as text: a Markdown table for people, CSV and `{"rows": [...]}` JSON for tools.

use std::fmt::Write as _;

use serde::Serialize;

use super::report::{BenchReport, BenchRow};

/// The CSV header, the [`BenchRow`] fields in order.
pub const CSV_HEADER: &str = "scenario,algorithm,runs,best,worst,mean,mean_length,success_rate,mean_ms";

#[derive(Serialize)]
struct Rows<'a> {
    rows: &'a [BenchRow],
}

/// `+0.12%`: how far `value` is above the scenario's shortest known length, or `–` without one.
fn over_shortest(row: &BenchRow) -> String {
    match crate::scenarios::find(&row.scenario).and_then(|s| s.shortest_length) {
        Some(shortest) if shortest > 0.0 => format!("{:+.2}%", 100.0 * (row.mean / shortest - 1.0)),
        _ => "–".to_owned(),
    }
}

impl BenchReport {
    /// The rows as a Markdown table (fitness and lengths in mm, 2 decimals as in the paper).
    pub fn to_markdown(&self) -> String {
        let mut out = String::from(
            "| scenario | algorithm | runs | best | worst | mean | mean vs shortest | mean length | collision-free | ms/run |\n\
             | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n",
        );
        for r in &self.rows {
            let successes = (r.success_rate * r.runs as f64).round() as usize;
            let _ = writeln!(
                out,
                "| {} | {} | {} | {:.2} | {:.2} | {:.2} | {} | {:.2} | {}/{} | {:.2} |",
                r.scenario,
                r.algorithm.as_str().to_uppercase(),
                r.runs,
                r.best,
                r.worst,
                r.mean,
                over_shortest(r),
                r.mean_length,
                successes,
                r.runs,
                r.mean_ms
            );
        }
        out
    }

    /// The rows as CSV with [`CSV_HEADER`], numbers at full precision.
    pub fn to_csv(&self) -> String {
        let mut out = format!("{CSV_HEADER}\n");
        for r in &self.rows {
            let _ = writeln!(
                out,
                "{},{},{},{},{},{},{},{},{}",
                r.scenario, r.algorithm, r.runs, r.best, r.worst, r.mean, r.mean_length, r.success_rate, r.mean_ms
            );
        }
        out
    }

    /// The rows alone as pretty JSON, `{"rows": [...]}`.
    pub fn rows_json(&self) -> Result<String, serde_json::Error> {
        serde_json::to_string_pretty(&Rows { rows: &self.rows })
    }
}

#[cfg(test)]
mod tests {
    use crate::benchmark::{BenchReport, BenchRow, BenchSpec};
    use crate::optimize::Algorithm;

    fn report() -> BenchReport {
        let row = BenchRow {
            scenario: "paper/one".into(),
            algorithm: Algorithm::Pso,
            runs: 4,
            best: 846.5,
            worst: 900.25,
            mean: 850.0,
            mean_length: 850.0,
            success_rate: 0.75,
            mean_ms: 3.5,
        };
        BenchReport { spec: BenchSpec::default(), rows: vec![row], curves: Vec::new() }
    }

    #[test]
    fn markdown_shows_counts_and_the_gap_to_the_shortest() {
        let md = report().to_markdown();
        let shortest = crate::scenarios::find("paper/one").and_then(|s| s.shortest_length).unwrap();
        let gap = format!("{:+.2}%", 100.0 * (850.0 / shortest - 1.0));
        let line = md.lines().nth(2).unwrap();
        assert_eq!(line, format!("| paper/one | PSO | 4 | 846.50 | 900.25 | 850.00 | {gap} | 850.00 | 3/4 | 3.50 |"));
    }

    #[test]
    fn csv_and_json_carry_the_row_fields() {
        let r = report();
        assert_eq!(r.to_csv().lines().nth(1), Some("paper/one,pso,4,846.5,900.25,850,850,0.75,3.5"));
        let json: serde_json::Value = serde_json::from_str(&r.rows_json().unwrap()).unwrap();
        assert_eq!(json["rows"][0]["algorithm"], "pso");
        assert_eq!(json["rows"][0]["success_rate"], 0.75);
    }
}
