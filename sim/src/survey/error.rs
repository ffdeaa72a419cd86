//! Why a survey or a test run could not be recorded.

use crate::agent::AgentError;
use crate::camera::CameraError;
use crate::radio::RadioError;
use thiserror::Error;
use wivi_dataset::FileError;

/// A run that stopped, with what it was doing.
#[derive(Debug, Error)]
pub enum RunError {
    /// The scenario is not usable, or the dataset could not be written.
    #[error(transparent)]
    File(#[from] FileError),
    /// The robot could not get somewhere.
    #[error("{context}: {error}")]
    Agent {
        /// What the robot was doing: `survey point P017 [12.00, 9.80]`.
        context: String,
        /// Why it could not.
        error: AgentError,
    },
    /// The radio could not be set up.
    #[error("radio: {0}")]
    Radio(#[from] RadioError),
    /// The camera could not be set up or render.
    #[error("camera: {0}")]
    Camera(#[from] CameraError),
}

impl RunError {
    /// An agent error while doing `context`.
    pub fn agent(context: impl Into<String>, error: AgentError) -> RunError {
        RunError::Agent {
            context: context.into(),
            error,
        }
    }
}
