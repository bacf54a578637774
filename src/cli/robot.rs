//! `eyrie robot check DIR|FILE`: reads a robot description without a server (a folder, a
//! `.urdf`, or a `.tar.gz` / `.zip` archive), as `PUT /v1/arms/{name}` would, and prints the
//! chain, collision bodies, self-collisions at the zero and named poses, and every problem.
//! Exit 0 when the arm registers, 1 when it does not, 2 when the files cannot be read.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use crate::kinematics::robot::archive::{self as robot_archive, ArchiveFormat};
use crate::kinematics::robot::check::{self as robot_check, RobotCheck};
use crate::kinematics::robot::package::{PackageChoice, RobotFiles};

/// Arguments of `eyrie robot`.
#[derive(Debug, clap::Args)]
pub struct RobotArgs {
    /// What to do with the robot.
    #[command(subcommand)]
    pub command: RobotCommand,
}

/// The `robot` verbs.
#[derive(Debug, clap::Subcommand)]
pub enum RobotCommand {
    /// Check a robot description as `PUT /v1/arms/{name}` reads it (like urdfdom's check_urdf).
    Check(CheckArgs),
}

/// Arguments of `eyrie robot check`.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    /// A description folder, a `.urdf` file, or a `.tar.gz` / `.tgz` / `.tar` / `.zip` archive.
    pub path: PathBuf,
    /// The URDF inside a folder or archive (default: the only `.urdf` nearest the top).
    #[arg(long)]
    pub urdf: Option<String>,
    /// The SRDF inside a folder or archive (default: the only `.srdf`; `none` for none).
    #[arg(long)]
    pub srdf: Option<String>,
    /// The SRDF group of the planning chain.
    #[arg(long)]
    pub group: Option<String>,
    /// Without a group: the chain's last link.
    #[arg(long)]
    pub tip_link: Option<String>,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
}

/// The files of `path` and, for a `.urdf`, its path among them.
fn files_of(path: &Path) -> Result<(RobotFiles, Option<String>), String> {
    let shown = path.display().to_string();
    if path.is_dir() {
        return RobotFiles::from_dir(path).map(|f| (f, None)).map_err(|e| e.to_string());
    }
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    if let Some(format) = ArchiveFormat::from_file_name(&name) {
        let bytes = std::fs::read(path).map_err(|e| format!("cannot read {shown}: {e}"))?;
        return robot_archive::unpack(&bytes, format, &shown).map(|f| (f, None)).map_err(|e| e.to_string());
    }
    if !name.to_ascii_lowercase().ends_with(".urdf") {
        return Err(format!("{shown}: give a folder, a .urdf file, or a .tar.gz / .zip archive"));
    }
    // A URDF in `<package>/urdf/` resolves its meshes in the package folder.
    let folder = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let folder = std::fs::canonicalize(folder).map_err(|e| format!("cannot read {shown}: {e}"))?;
    let root = match folder.parent() {
        Some(parent) if folder.file_name().is_some_and(|n| n == "urdf") => parent,
        _ => folder.as_path(),
    };
    let files = RobotFiles::from_dir(root).map_err(|e| e.to_string())?;
    let top = root.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "robot".to_owned());
    let inside = std::fs::canonicalize(path).map_err(|e| format!("cannot read {shown}: {e}"))?;
    let relative = inside.strip_prefix(root).map_err(|_| format!("{shown} is not under {}", root.display()))?;
    Ok((files, Some(format!("{top}/{}", relative.to_string_lossy()))))
}

/// Runs `eyrie robot`.
pub fn run(args: &RobotArgs) -> ExitCode {
    match &args.command {
        RobotCommand::Check(a) => check(a),
    }
}

fn check(args: &CheckArgs) -> ExitCode {
    let (files, urdf) = match files_of(&args.path) {
        Ok(found) => found,
        Err(e) => return super::CliError::invalid("path", e).with_exit(2).report(),
    };
    let choice = PackageChoice {
        urdf: args.urdf.clone().or(urdf),
        srdf: args.srdf.clone(),
        group: args.group.clone(),
        tip_link: args.tip_link.clone(),
    };
    let report = match files.urdf_arm(&choice, &args.path.display().to_string()) {
        Ok(arm) => robot_check::check(&arm),
        Err(e) => RobotCheck {
            problems: vec![robot_check::Problem { severity: "error", message: e.to_string() }],
            ..RobotCheck::default()
        },
    };
    let printed = if args.json {
        super::output::print_json(&report)
    } else {
        super::output::print_text(robot_check::text(&report).trim_end())
    };
    if report.has_error() { ExitCode::from(1) } else { printed }
}
