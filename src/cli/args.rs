//! Command-line interface: one verb per subcommand, flags with environment fallbacks.

use clap::{Parser, Subcommand};

/// Eyrie: motion planning for 6-axis arms, as an HTTP service and on the command line.
#[derive(Debug, Parser)]
#[command(name = "eyrie", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The verbs.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run the HTTP service.
    Serve(super::serve::ServeArgs),
    /// Check that a running service answers `/healthz` (for container health checks).
    Healthcheck(super::healthcheck::HealthcheckArgs),
    /// Forward kinematics: joint angles (rad) → flange/tool pose, printed as JSON.
    Fk(super::fk::FkArgs),
    /// Inverse kinematics: a pose → every joint solution, printed as JSON.
    Ik(super::ik::IkArgs),
    /// Monte Carlo workspace sweep, printed as JSON.
    Workspace(super::workspace::WorkspaceArgs),
    /// Plan one request (a file or `-` for stdin) and print the plan result as JSON.
    Plan(super::plan::PlanArgs),
    /// Reproduce Table 2: every scenario × algorithm × run.
    Bench(super::bench::BenchArgs),
    /// MotionBenchMaker: plan every valid problem of the family folders, print VAMP's table.
    Mbm(super::mbm::MbmArgs),
    /// Robot descriptions: `eyrie robot check DIR|FILE` reads one as the service would.
    Robot(super::robot::RobotArgs),
}
