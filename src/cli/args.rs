//! Command-line interface: one verb per subcommand, flags with environment fallbacks.

use clap::{Parser, Subcommand};

/// The top-level help's first line.
const ABOUT: &str = "Eyrie: motion planning for 6-axis arms (D-H tables and URDF robots) as an HTTP service \
                     and on the command line: point and arm planning, time-parameterised trajectories, \
                     kinematics, benchmarks. Failures print the API's error object on stderr.";

/// Eyrie: motion planning for 6-axis arms, as an HTTP service and on the command line.
#[derive(Debug, Parser)]
#[command(name = "eyrie", version, about = ABOUT, long_about = None)]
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
    /// Forward kinematics: joint angles (rad) → tool pose and joint frames, as `POST /v1/kinematics/fk` answers.
    Fk(super::fk::FkArgs),
    /// Inverse kinematics: a tool pose → every joint solution, as `POST /v1/kinematics/ik` answers.
    Ik(super::ik::IkArgs),
    /// Monte Carlo workspace sweep, as `POST /v1/kinematics/workspace` answers.
    Workspace(super::workspace::WorkspaceArgs),
    /// Plan one request (a file, or `-` for stdin) and print the result `POST /v1/plan` gives.
    Plan(super::plan::PlanArgs),
    /// Reproduce Table 2: every scenario × algorithm × run.
    Bench(super::bench::BenchArgs),
    /// MotionBenchMaker: plan every valid problem of the family folders, print VAMP's table.
    Mbm(super::mbm::MbmArgs),
    /// Robot descriptions: `eyrie robot check DIR|FILE` reads one as the service would.
    Robot(super::robot::RobotArgs),
}
