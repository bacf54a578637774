//! The `--arm` option of `fk`, `ik` and `workspace`: every form the API's `arm` takes — a
//! built-in name, a JSON file holding what the API's `arm` field holds (a D-H arm or a URDF
//! arm object), or a `.urdf` file with `--srdf` and `--group` (or `--tip-link`).

use std::path::{Path, PathBuf};

use super::error::CliError;
use crate::kinematics::ArmInput;

/// The `--arm`, `--srdf` and `--group` options.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct ArmArg {
    /// The arm: a built-in name (`paper`, `ur5`, `ur5e`, `ur10e`), a JSON file holding what the
    /// API's `arm` field holds (a D-H arm, or `{"urdf": …}`), or a `.urdf` file (meshes are read
    /// next to it); the paper's Table 1 arm when absent.
    #[arg(long, value_name = "NAME|FILE")]
    pub arm: Option<String>,
    /// The SRDF of a `.urdf` arm: planning groups and the link pairs never checked.
    #[arg(long, value_name = "FILE")]
    pub srdf: Option<PathBuf>,
    /// The SRDF group whose chain is planned (with `--srdf`).
    #[arg(long, requires = "srdf")]
    pub group: Option<String>,
    /// Without `--group`: the link a `.urdf` arm's chain ends at (default: its only leaf).
    #[arg(long, value_name = "LINK", conflicts_with = "group")]
    pub tip_link: Option<String>,
}

impl ArmArg {
    /// The arm as the API's `arm` field would carry it (`None`: the paper's); names are resolved
    /// later, by the same code as the API's.
    pub fn input(&self) -> Result<Option<ArmInput>, CliError> {
        let Some(arm) = &self.arm else {
            return match (&self.srdf, &self.tip_link) {
                (None, None) => Ok(None),
                (Some(_), _) => Err(CliError::invalid("srdf", "--srdf needs a URDF --arm (a .urdf file)")),
                (None, Some(_)) => Err(CliError::invalid("tip_link", "--tip-link needs a URDF --arm (a .urdf file)")),
            };
        };
        let path = Path::new(arm);
        let is_urdf = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("urdf"));
        if is_urdf {
            let mut urdf = crate::mbm::urdf_arm_from_files(path, self.srdf.as_deref(), self.group.as_deref())
                .map_err(|e| CliError::invalid("arm", e.to_string()))?;
            urdf.tip_link.clone_from(&self.tip_link);
            return Ok(Some(ArmInput::Urdf(urdf)));
        }
        if self.srdf.is_some() || self.tip_link.is_some() {
            let flag = if self.srdf.is_some() { "srdf" } else { "tip_link" };
            return Err(CliError::invalid(flag, "--srdf and --tip-link need a URDF --arm (a .urdf file)"));
        }
        if !path.is_file() && !arm.contains(['/', '\\', '.']) {
            return Ok(Some(ArmInput::Name(arm.clone())));
        }
        let text = std::fs::read_to_string(path).map_err(|e| CliError::invalid("arm", format!("{arm}: {e}")))?;
        let input: ArmInput = serde_json::from_str(&text)
            .map_err(|e| CliError::invalid("arm", format!("{arm}: not an arm as the API takes it: {e}")))?;
        Ok(Some(input))
    }
}
