//! `eyrie bench`: the paper's Table 2, reproduced (every scenario × algorithm × run), printed as
//! a Markdown table, JSON rows or CSV.

use std::io::IsTerminal;
use std::process::ExitCode;

use indicatif::{ProgressBar, ProgressStyle};

use crate::benchmark::{BenchProgress, BenchSpec, run_bench};
use crate::optimize::Algorithm;

/// How `eyrie bench` prints the table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum BenchFormat {
    /// A Markdown table (default).
    #[default]
    Markdown,
    /// `{"rows": [...]}`.
    Json,
    /// CSV with a header line.
    Csv,
}

/// Arguments of `eyrie bench`. Defaults: the paper's four scenarios, all six algorithms, 30 runs
/// of 50 × 200 with 3 waypoints.
#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// Comma-separated point scenarios, e.g. `paper/four,paper/one` (default: every `paper/*`).
    #[arg(long, value_delimiter = ',')]
    pub scenarios: Vec<String>,
    /// Comma-separated algorithms, e.g. `igeo,geo` (default: all six).
    #[arg(long, value_delimiter = ',', value_parser = parse_algorithm)]
    pub algorithms: Vec<Algorithm>,
    /// Runs per scenario × algorithm (at most 100).
    #[arg(long, default_value_t = 30)]
    pub runs: usize,
    /// Population of every run.
    #[arg(long, default_value_t = 50)]
    pub population: usize,
    /// Iterations of every run.
    #[arg(long, default_value_t = 200)]
    pub iterations: usize,
    /// Interpolation points of every path.
    #[arg(long, default_value_t = 3)]
    pub waypoints: usize,
    /// Seed of run 0; run r uses seed + r, as `eyrie plan` would with that seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Output format.
    #[arg(long, value_enum, default_value_t = BenchFormat::Markdown)]
    pub format: BenchFormat,
    /// Also write the convergence figure(s) as SVG into this folder (created when missing).
    #[arg(long, value_name = "DIR")]
    pub plots: Option<std::path::PathBuf>,
}

fn parse_algorithm(name: &str) -> Result<Algorithm, String> {
    let known: Vec<&str> = Algorithm::ALL.iter().map(|a| a.as_str()).collect();
    Algorithm::parse(name).ok_or_else(|| format!("unknown algorithm `{name}`; known: {}", known.join(", ")))
}

impl BenchArgs {
    /// The bench spec these arguments ask for.
    pub fn spec(&self) -> BenchSpec {
        let defaults = BenchSpec::default();
        BenchSpec {
            scenarios: if self.scenarios.is_empty() { defaults.scenarios } else { self.scenarios.clone() },
            algorithms: if self.algorithms.is_empty() { defaults.algorithms } else { self.algorithms.clone() },
            runs: self.runs,
            population: self.population,
            iterations: self.iterations,
            waypoints: self.waypoints,
            seed: self.seed,
            deadline_ms: None,
        }
    }
}

/// A progress bar on stderr when it is a terminal; hidden when piped.
fn progress_bar(total: usize) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(total as u64);
    if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {elapsed} elapsed, ~{eta} left") {
        bar.set_style(style);
    }
    bar
}

/// Runs `eyrie bench`.
pub fn run(args: &BenchArgs) -> ExitCode {
    let spec = args.spec();
    let bar = progress_bar(spec.total_runs());
    let report = run_bench(&spec, None, &|p: BenchProgress| bar.set_position(p.completed as u64));
    bar.finish_and_clear();
    let report = match report {
        Ok(report) => report,
        Err(e) => return super::CliError::from(e).report(),
    };
    if let Some(dir) = &args.plots {
        match crate::plots::write_bench_plots(dir, &report) {
            Ok(files) => files.iter().for_each(|f| eprintln!("eyrie: wrote {}", f.display())),
            Err(e) => return super::CliError::invalid("plots", e.to_string()).report(),
        }
    }
    match args.format {
        BenchFormat::Markdown => super::output::print_text(report.to_markdown().trim_end()),
        BenchFormat::Csv => super::output::print_text(report.to_csv().trim_end()),
        BenchFormat::Json => match report.rows_json() {
            Ok(json) => super::output::print_text(&json),
            Err(e) => {
                super::CliError::new(crate::error_code::ErrorCode::Internal, format!("could not encode the table: {e}"))
                    .report()
            }
        },
    }
}
